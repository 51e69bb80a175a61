#include "driver/run.hpp"

#include <omp.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "analysis/observables.hpp"
#include "core/threads.hpp"
#include "driver/run_output.hpp"
#include "io/atomic_file.hpp"
#include "io/case_file.hpp"
#include "io/checkpoint.hpp"
#include "io/run_directory.hpp"
#include "io/vtu.hpp"
#include "solver/simulation.hpp"

namespace sedsph {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// --- signals: the first SIGINT/SIGTERM asks the run to stop after the current step; a second one
// exits at once (the last complete outputs are on disk, since every write is atomic).
std::atomic<int> g_signal{0};

extern "C" void on_signal(int sig) {
  if (g_signal.exchange(sig) != 0) ::_exit(128 + sig);
}

// Test hook (SEDSPH_TEST_HOLD_AFTER_SIGNAL=1): once the first signal is noticed, say so on stderr
// and wait, so a test sends the second one while the first is provably being handled.
void hold_for_second_signal_if_testing() {
  static const bool hold = std::getenv("SEDSPH_TEST_HOLD_AFTER_SIGNAL") != nullptr;
  if (!hold) return;
  std::cerr << "sedsph: holding after the first signal (SEDSPH_TEST_HOLD_AFTER_SIGNAL)"
            << std::endl;
  while (true) ::pause();  // the second signal's handler exits the process
}

// Test hook (SEDSPH_TEST_INTERRUPT_AT_STEP=N): the run behaves as if SIGTERM arrived during step
// N, so that a test interrupts it at a chosen step (the restart's bitwise CTest).
long interrupt_step_for_testing() {
  static const long step = [] {
    const char* s = std::getenv("SEDSPH_TEST_INTERRUPT_AT_STEP");
    return s ? std::atol(s) : -1L;
  }();
  return step;
}

class SignalGuard {
 public:
  SignalGuard() {
    g_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    ::sigaction(SIGINT, &sa, &old_int_);
    ::sigaction(SIGTERM, &sa, &old_term_);
    // With a file-size limit, a write past it fails with EFBIG (reported) instead of killing us.
    std::signal(SIGXFSZ, SIG_IGN);
  }
  ~SignalGuard() {
    ::sigaction(SIGINT, &old_int_, nullptr);
    ::sigaction(SIGTERM, &old_term_, nullptr);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

std::string fmt_seconds(double s) {
  std::ostringstream os;
  if (s < 120)
    os << std::fixed << std::setprecision(0) << s << " s";
  else if (s < 7200)
    os << std::fixed << std::setprecision(1) << s / 60 << " min";
  else
    os << std::fixed << std::setprecision(1) << s / 3600 << " h";
  return os.str();
}

// The first line where two texts differ, for the restart refusal message.
std::string first_difference(const std::string& a, const std::string& b) {
  std::istringstream sa(a), sb(b);
  std::string la, lb;
  while (true) {
    const bool ga = static_cast<bool>(std::getline(sa, la)),
               gb = static_cast<bool>(std::getline(sb, lb));
    if (!ga && !gb) return "";
    if (!ga || !gb || la != lb)
      return "checkpoint has '" + (ga ? la : "") + "', the case has '" + (gb ? lb : "") + "'";
  }
}

// The newest checkpoint of dir that reads back intact; older ones are tried if it does not.
bool load_newest_checkpoint(const std::string& dir, Checkpoint& out, std::string& used,
                            std::string& why) {
  for (const auto& f : RunOutput::list_checkpoints(dir)) {
    try {
      out = read_checkpoint(f);
      used = f;
      return true;
    } catch (const CheckpointError& e) {
      why += std::string(e.what()) + "; ";
    }
  }
  return false;
}

// Time shares of this process's steps, pair interactions and memory: a line for the log, and
// performance.json in the run directory (read by bench/run_cases.py).
std::string fixed1(double x) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(1) << x;
  return os.str();
}

// The peak resident memory of this process (bytes): VmHWM, the high-water mark of its own address
// space. Not getrusage's ru_maxrss: Linux folds into it the resident size of the process that
// exec'd it (the parent at fork), so a run started from a 12 MB Python script reported 12 MB.
double peak_resident_bytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmHWM:", 0) == 0)
      return 1024.0 * std::stod(line.substr(6));  // "VmHWM:  11256 kB"
  struct rusage ru {};
  ::getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss * 1024.0;
}

// steps, wall: this run's (a restart's window); first_step: the step it started from.
std::string performance_report(const Simulation& sim, long steps, long first_step, double wall,
                               const std::string& dir) {
  const StepTimings& t = sim.timings();
  const double timed = t.neighbours + t.rates + t.viscous + t.integration;
  const double n = static_cast<double>(sim.particles().size());
  const double bytes_per_particle = peak_resident_bytes() / n;
  const double pairs_per_eval = t.evaluations ? static_cast<double>(t.pairs) / t.evaluations : 0;
  const double ns_per_pair = t.pairs ? 1e9 * t.rates / static_cast<double>(t.pairs) : 0;
  std::ostringstream js;
  js << std::setprecision(6) << "{\n  \"particles\": " << sim.particles().size()
     << ",\n  \"steps\": " << steps << ",\n  \"first_step\": " << first_step
     << ",\n  \"threads\": " << omp_get_max_threads() << ",\n  \"wall_s\": " << wall
     << ",\n  \"neighbour_search_s\": " << t.neighbours
     << ",\n  \"neighbour_list_builds\": " << t.list_builds
     << ",\n  \"rate_evaluation_s\": " << t.rates << ",\n  \"implicit_viscosity_s\": " << t.viscous
     << ",\n  \"implicit_solves\": " << t.viscous_solves
     << ",\n  \"implicit_iterations\": " << t.viscous_iterations
     << ",\n  \"implicit_unconverged\": " << t.viscous_unconverged
     << ",\n  \"integration_s\": " << t.integration
     << ",\n  \"output_and_other_s\": " << wall - timed
     << ",\n  \"rate_evaluations\": " << t.evaluations
     << ",\n  \"pairs_per_evaluation\": " << pairs_per_eval
     << ",\n  \"ns_per_pair\": " << ns_per_pair
     << ",\n  \"peak_rss_bytes_per_particle\": " << bytes_per_particle << "\n}\n";
  write_file_atomic(dir + "/performance.json", js.str());
  auto pct = [&](double x) { return wall > 0 ? 100.0 * x / wall : 0.0; };
  std::ostringstream os;
  os << std::fixed << std::setprecision(1) << "time: neighbour search " << t.neighbours << " s ("
     << pct(t.neighbours) << " %, " << t.list_builds << " list builds), rate evaluation " << t.rates
     << " s (" << pct(t.rates) << " %), "
     << (t.viscous_solves
             ? "implicit viscosity " + fixed1(t.viscous) + " s (" + fixed1(pct(t.viscous)) +
                   " %, " + std::to_string(t.viscous_iterations / t.viscous_solves) +
                   " CG iterations per solve" +
                   (t.viscous_unconverged ? ", " + std::to_string(t.viscous_unconverged) +
                                                " solves hit the iteration cap"
                                          : std::string()) +
                   "), "
             : std::string())
     << "integration " << t.integration << " s (" << pct(t.integration) << " %), output and other "
     << wall - timed << " s (" << pct(wall - timed) << " %); " << std::setprecision(0)
     << pairs_per_eval << " pairs per evaluation, " << std::setprecision(2) << ns_per_pair
     << " ns per pair; peak memory " << std::setprecision(0) << bytes_per_particle
     << " bytes per particle";
  return os.str();
}

}  // namespace

std::string config_fingerprint(const Config& cfg) {
  Config c = cfg;
  c.end_time = 0;
  c.checkpoint_interval = 0;
  return to_toml(c);
}

int run_case(const Config& cfg, const RunOptions& opt) {
  const bool restart = !opt.restart_dir.empty();
  const std::string dir = restart               ? opt.restart_dir
                          : opt.out_dir.empty() ? "runs/" + cfg.name
                                                : opt.out_dir;
  if (restart && !opt.out_dir.empty() && fs::path(opt.out_dir) != fs::path(opt.restart_dir)) {
    std::cerr << "sedsph: --restart continues the run in its own directory; do not give --out "
              << opt.out_dir << "\n";
    return kBadInput;
  }
  const ThreadChoice threads = apply_thread_policy(opt.threads);

  // Everything that can refuse the run happens before anything is written.
  Checkpoint ckpt;
  std::string ckpt_file;
  if (restart) {
    std::string why;
    if (!load_newest_checkpoint(dir, ckpt, ckpt_file, why)) {
      std::cerr << "sedsph: no usable checkpoint in " << dir << "/checkpoints"
                << (why.empty() ? "" : ": " + why) << "\n";
      return kBadInput;
    }
    if (!why.empty())
      std::cerr << "sedsph: warning: skipped " << why << "restarting from " << ckpt_file << "\n";
    const std::string diff =
        first_difference(ckpt.state.config_fingerprint, config_fingerprint(cfg));
    if (!diff.empty()) {
      std::cerr << "sedsph: " << cfg.source_file << " does not describe the run in " << ckpt_file
                << " (only run.end_time and run.checkpoint_interval may change on restart): "
                << diff << "\n";
      return kBadInput;
    }
  }
  const std::string fingerprint = fingerprint_hash(config_fingerprint(cfg));
  DirectoryCheck dircheck =
      restart ? check_restart_directory(dir, fingerprint) : prepare_run_directory(dir, opt.force);
  if (!dircheck.error.empty()) {
    std::cerr << "sedsph: " << dircheck.error << "\n";
    return kBadInput;
  }

  std::unique_ptr<RunOutput> out;
  try {
    make_directories(dir);
    // (a new or empty directory is locked here, before the first file: two runs started into
    // it at once cannot both write it)
    if (const std::string busy = dircheck.lock.take(dir); !busy.empty()) {
      std::cerr << "sedsph: " << busy << "\n";
      return kBadInput;
    }
    if (!restart) write_run_marker(dir, {1, cfg.name, cfg.source_file, fingerprint, ""});
    out = std::make_unique<RunOutput>(cfg, dir);
  } catch (const IoError& e) {  // an output directory that cannot be created is bad input
    std::cerr << "sedsph: " << e.what() << " (choose a writable --out directory)\n";
    return kBadInput;
  }
  SignalGuard signals;
  const auto t_start = Clock::now();
  const double wall0 = restart ? ckpt.state.wall_seconds : 0.0;
  auto wall = [&] { return wall0 + std::chrono::duration<double>(Clock::now() - t_start).count(); };
  const bool tty = ::isatty(2);
  try {
    std::unique_ptr<Simulation> simp;
    RunState rs;
    if (restart) {
      rs = std::move(ckpt.state);
      SolverResume r{rs.time,
                     rs.dt,
                     rs.step,
                     rs.escaped,
                     rs.initial_fluid,
                     static_cast<DtLimit>(rs.dt_limit),
                     std::move(rs.list_built_at),
                     rs.current_integral,
                     rs.current ? rs.current_force : NAN};
      rs.list_built_at = {};
      simp = std::make_unique<Simulation>(cfg, std::move(ckpt.particles), r);
      out->resume(rs);
    } else {
      simp = std::make_unique<Simulation>(cfg);
      rs.next_frame = cfg.output_interval;
      rs.next_row = cfg.series_interval;
      rs.next_checkpoint = cfg.checkpoint_interval;
      rs.config_fingerprint = config_fingerprint(cfg);
    }
    Simulation& sim = *simp;
    const long first_step = sim.step_count();  // (a restart's: the steps before its checkpoint)
    const double first_time = sim.time();
    {
      std::ostringstream os;
      os << "sedsph " SEDSPH_VERSION " case " << cfg.source_file << ": " << sim.stats().fluid
         << " fluid + " << sim.stats().boundary << " boundary particles, dx = " << cfg.dx
         << " m, h = " << cfg.h() << " m, c0 = " << sim.sound_speed() << " m/s, kernel "
         << to_string(cfg.kernel) << ", " << threads.threads << " threads (" << threads.reason
         << ")";
      if (restart)
        os << "; restarted at t = " << sim.time() << " s, step " << sim.step_count() << " from "
           << ckpt_file;
      out->log(os.str());
      std::cerr << os.str() << "\n";
    }
    if (!dircheck.kept.empty()) {  // --force deleted sedsph's outputs only; say what else is there
      std::string kept = "--force kept what sedsph did not write in " + dir + ":";
      for (const auto& k : dircheck.kept) kept += " " + k;
      out->log(kept);
      std::cerr << "sedsph: " << kept << "\n";
    }
    if (!restart) {
      out->series_row(sim, 0);
      out->gauge_rows(sim);
      out->frame(sim);
    }
    auto save_checkpoint = [&] {
      rs.time = sim.time();
      rs.dt = sim.dt();
      rs.step = sim.step_count();
      rs.escaped = sim.escaped();
      rs.initial_fluid = sim.initial_fluid();
      rs.dt_limit = static_cast<std::uint32_t>(sim.dt_limit());
      rs.current = std::isfinite(cfg.target_velocity);
      rs.current_integral = sim.current_integral();
      rs.current_force = sim.body_force()[0];
      rs.wall_seconds = wall();
      const std::string f = out->checkpoint(sim, rs);
      out->log("checkpoint " + f + " at t = " + std::to_string(sim.time()) + " s");
    };
    double last_progress = 0;
    std::size_t escaped_logged = sim.escaped();
    const double eps_t = 1e-12 * cfg.end_time;
    const bool watch_ke = cfg.stop_kinetic_fraction > 0;
    while (sim.time() < cfg.end_time - eps_t) {
      try {
        sim.step();
      } catch (const BlowUp& e) {
        out->blowup_frame(sim);
        out->flush_series();
        const std::string msg =
            std::string("run stopped: ") + e.what() +
            "; the state is in frames/blowup.vtu, the last good frames and checkpoints are kept";
        out->log(msg);
        if (tty) std::cerr << "\n";
        std::cerr << "sedsph: " << msg << "\n";
        return kBlowUp;
      }
      if (sim.escaped() != escaped_logged) {
        out->log(std::to_string(sim.escaped() - escaped_logged) +
                 " fluid particle(s) left the domain box by t = " + std::to_string(sim.time()) +
                 " s and were removed (" + std::to_string(sim.escaped()) + " in all)");
        escaped_logged = sim.escaped();
      }
      bool at_rest = false;
      if (watch_ke) {
        const double ke = sim.stats().kinetic_energy;
        rs.ke_peak = std::max(rs.ke_peak, ke);
        at_rest = rs.ke_peak > 0 && ke < cfg.stop_kinetic_fraction * rs.ke_peak;
        if (at_rest)
          out->log("at rest: kinetic energy " + std::to_string(ke) +
                   " J/m < run.stop_kinetic_fraction x peak " + std::to_string(rs.ke_peak) +
                   " J/m at t = " + std::to_string(sim.time()) + " s");
      }
      if (sim.time() >= rs.next_row - eps_t || at_rest) {
        out->series_row(sim, wall());
        while (rs.next_row <= sim.time() + eps_t) rs.next_row += cfg.series_interval;
      }
      out->gauge_rows(sim);
      if (sim.step_count() == interrupt_step_for_testing()) g_signal = SIGTERM;
      const bool interrupted = g_signal.load() != 0;
      if (interrupted) hold_for_second_signal_if_testing();
      const bool scheduled =
          sim.time() >= rs.next_frame - eps_t || sim.time() >= cfg.end_time - eps_t || at_rest;
      if (interrupted && !scheduled) out->interrupt_frame(sim);
      if (scheduled) {
        out->frame(sim);
        std::ostringstream os;
        os << "t = " << sim.time() << " s, step " << sim.step_count() << ", dt = " << sim.dt()
           << " s (" << to_string(sim.dt_limit())
           << "-limited), KE = " << sim.stats().kinetic_energy << " J/m, wall " << std::fixed
           << std::setprecision(1) << wall() << " s";
        out->log(os.str());
        while (rs.next_frame <= sim.time() + eps_t) rs.next_frame += cfg.output_interval;
      }
      if (sim.time() >= rs.next_checkpoint - eps_t) {
        while (rs.next_checkpoint <= sim.time() + eps_t)
          rs.next_checkpoint += cfg.checkpoint_interval;
        save_checkpoint();
      }
      if (interrupted) {
        save_checkpoint();
        const std::string msg =
            std::string("interrupted by ") + (g_signal.load() == SIGINT ? "SIGINT" : "SIGTERM") +
            " at t = " + std::to_string(sim.time()) + " s; continue with: sedsph run " +
            cfg.source_file + " --restart " + dir;
        out->log(msg);
        if (tty) std::cerr << "\n";
        std::cerr << "sedsph: " << msg << "\n";
        return kInterrupted;
      }
      if (at_rest) break;
      if (opt.progress && wall() - last_progress > (tty ? 0.5 : 10.0)) {
        last_progress = wall();
        const double rate = sim.step_count() / std::max(wall(), 1e-9);
        const double eta = (cfg.end_time - sim.time()) / std::max(sim.time(), 1e-30) * wall();
        std::cerr << (tty ? "\r" : "") << "t = " << std::setprecision(4) << sim.time() << " / "
                  << cfg.end_time << " s  " << std::fixed << std::setprecision(0) << rate
                  << " steps/s  ETA " << fmt_seconds(eta) << std::defaultfloat << "    "
                  << (tty ? "" : "\n") << std::flush;
      }
    }
    if (opt.progress && tty) std::cerr << "\n";
    save_checkpoint();
    // The speed is this run's own (its steps in its wall time); a restart also names the totals.
    const long steps = sim.step_count() - first_step;
    const double run_wall = wall() - wall0;
    const double ns =
        1e9 * run_wall / (static_cast<double>(std::max(steps, 1L)) * sim.particles().size());
    std::ostringstream os;
    os << "finished: t = " << sim.time() << " s in " << steps << " steps, " << std::fixed
       << std::setprecision(1) << run_wall << " s wall, " << std::setprecision(0) << ns
       << " ns per particle per step";
    if (restart)
      os << " (this run, from t = " << std::defaultfloat << std::setprecision(6) << first_time
         << " s; in all " << sim.step_count() << " steps, " << std::fixed << std::setprecision(1)
         << wall() << " s wall)";
    out->log(os.str());
    out->log(performance_report(sim, steps, first_step, run_wall, dir));
    out->flush_series();
    std::cerr << os.str() << "\n";
  } catch (const IoError& e) {
    if (tty) std::cerr << "\n";
    const std::string msg =
        std::string(e.what()) + "; the run stopped (earlier outputs are intact)";
    try {
      out->log(msg);
    } catch (const IoError&) {
    }  // the log may be what failed
    std::cerr << "sedsph: " << msg << "\n";
    return kIoFailure;
  } catch (const CaseError& e) {
    std::cerr << "sedsph: " << e.what() << "\n";
    return kBadInput;
  }
  return kOk;
}

}  // namespace sedsph
