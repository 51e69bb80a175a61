#include "driver/run.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <omp.h>
#include <sstream>
#include <unistd.h>

#include "analysis/observables.hpp"
#include "io/atomic_file.hpp"
#include "io/case_file.hpp"
#include "io/vtu.hpp"
#include "solver/simulation.hpp"

namespace sedsph {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

class RunOutput {
 public:
  RunOutput(const Config& cfg, std::string dir) : cfg_(cfg), dir_(std::move(dir)) {
    make_directories(dir_ + "/frames");
    make_directories(dir_ + "/profiles");
    log_.open(dir_ + "/run.log", std::ios::app);
    if (!log_) throw IoError("cannot write " + dir_ + "/run.log");
    write_file_atomic(dir_ + "/config.toml", to_toml(cfg));
    std::ostringstream h;
    h << "time,step,dt,dt_limit,kinetic_energy";
    for (const auto& ph : cfg.phases) h << ",mass_" << ph.name;
    h << ",max_speed,n_fluid,n_boundary,n_escaped,front_x,wall_seconds\n";
    header_ = h.str();
  }

  void log(const std::string& line) {
    log_ << line << "\n";
    log_.flush();
  }

  void series_row(const Simulation& sim, double wall) {
    const Stats s = sim.stats();
    std::ostringstream r;
    r << std::setprecision(10) << sim.time() << "," << sim.step_count() << "," << sim.dt() << ","
      << to_string(sim.dt_limit()) << "," << s.kinetic_energy;
    for (double m : s.mass_per_phase) r << "," << std::setprecision(17) << m;
    r << std::setprecision(10) << "," << s.max_speed << "," << s.fluid << "," << s.boundary << "," << sim.escaped() << ","
      << front_position(sim, any_fluid()) << "," << wall << "\n";
    rows_ += r.str();
  }

  void frame(const Simulation& sim, const std::string& name_override = "") {
    const bool regular = name_override.empty();
    std::ostringstream name;
    name << "frame_" << std::setw(5) << std::setfill('0') << frames_.size();
    const std::string base = regular ? name.str() : name_override;
    write_file_atomic(dir_ + "/frames/" + base + ".vtu", vtu_document(sim.particles(), cfg_, sim.time()));
    if (!regular) return;
    frames_.push_back({sim.time(), "frames/" + base + ".vtu"});
    write_file_atomic(dir_ + "/frames.pvd", pvd_document(frames_));
    write_profiles(sim, base);
    flush_series();
  }

  void flush_series() { write_file_atomic(dir_ + "/series.csv", header_ + rows_); }

 private:
  // Top of each phase (and of its motionless part) on bins of width dx, for the analysis tools.
  void write_profiles(const Simulation& sim, const std::string& base) {
    std::vector<Profile> cols;
    std::ostringstream h;
    h << "x";
    for (std::size_t k = 0; k < cfg_.phases.size(); ++k) {
      cols.push_back(surface_profile(sim, phase_is(static_cast<int>(k))));
      h << ",top_" << cfg_.phases[k].name;
      if (cfg_.phases[k].is_sediment()) {
        cols.push_back(surface_profile(sim, phase_slower_than(static_cast<int>(k), cfg_.bed_speed_threshold)));
        h << ",bed_" << cfg_.phases[k].name;
      }
    }
    std::ostringstream os;
    os << "# t = " << std::setprecision(10) << sim.time() << " s\n" << h.str() << "\n";
    for (std::size_t b = 0; b < cols[0].top.size(); ++b) {
      os << cols[0].x(b);
      for (const auto& c : cols) os << "," << c.at(b);
      os << "\n";
    }
    write_file_atomic(dir_ + "/profiles/" + base + ".csv", os.str());
  }

  const Config& cfg_;
  std::string dir_;
  std::ofstream log_;
  std::string header_, rows_;
  std::vector<PvdEntry> frames_;
};

std::string fmt_seconds(double s) {
  std::ostringstream os;
  if (s < 120) os << std::fixed << std::setprecision(0) << s << " s";
  else if (s < 7200) os << std::fixed << std::setprecision(1) << s / 60 << " min";
  else os << std::fixed << std::setprecision(1) << s / 3600 << " h";
  return os.str();
}

}  // namespace

int run_case(const Config& cfg, const RunOptions& opt) {
  const std::string dir = opt.out_dir.empty() ? "runs/" + cfg.name : opt.out_dir;
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  {
    std::error_code ec;
    if (fs::exists(dir, ec) && !fs::is_empty(dir, ec) && !opt.force) {
      std::cerr << "sedsph: output directory " << dir << " exists and is not empty; use --force to overwrite it\n";
      return kBadInput;
    }
    if (opt.force && fs::exists(dir, ec)) {
      for (const char* sub : {"frames", "profiles"}) fs::remove_all(fs::path(dir) / sub, ec);
      for (const char* f : {"frames.pvd", "series.csv", "run.log", "config.toml", "summary.txt"})
        fs::remove(fs::path(dir) / f, ec);
    }
  }
  std::unique_ptr<RunOutput> out;
  try {
    make_directories(dir);
    out = std::make_unique<RunOutput>(cfg, dir);
  } catch (const IoError& e) {
    std::cerr << "sedsph: " << e.what() << "\n";
    return kIoFailure;
  }
  const auto t_start = Clock::now();
  auto wall = [&] { return std::chrono::duration<double>(Clock::now() - t_start).count(); };
  const bool tty = ::isatty(2);
  try {
    Simulation sim(cfg);
    {
      std::ostringstream os;
      os << "sedsph " SEDSPH_VERSION " case " << cfg.source_file << ": " << sim.stats().fluid << " fluid + "
         << sim.stats().boundary << " boundary particles, dx = " << cfg.dx << " m, h = " << cfg.h() << " m, c0 = "
         << sim.sound_speed() << " m/s, kernel " << to_string(cfg.kernel) << ", " << omp_get_max_threads() << " threads";
      out->log(os.str());
      std::cerr << os.str() << "\n";
    }
    out->series_row(sim, 0);
    out->frame(sim);
    double next_frame = cfg.output_interval, next_row = cfg.series_interval;
    double last_progress = 0, ke_peak = 0;
    const double eps_t = 1e-12 * cfg.end_time;
    while (sim.time() < cfg.end_time - eps_t) {
      try {
        sim.step();
      } catch (const BlowUp& e) {
        out->frame(sim, "blowup");
        out->flush_series();
        const std::string msg = std::string("run stopped: ") + e.what() +
                                "; the state is in frames/blowup.vtu, the last good frames are kept";
        out->log(msg);
        if (tty) std::cerr << "\n";
        std::cerr << "sedsph: " << msg << "\n";
        return kBlowUp;
      }
      const double ke = sim.stats().kinetic_energy;
      ke_peak = std::max(ke_peak, ke);
      const bool at_rest = cfg.stop_kinetic_fraction > 0 && ke_peak > 0 && ke < cfg.stop_kinetic_fraction * ke_peak;
      if (at_rest) {
        out->series_row(sim, wall());
        out->frame(sim);
        out->log("at rest: kinetic energy " + std::to_string(ke) + " J/m < run.stop_kinetic_fraction x peak " +
                 std::to_string(ke_peak) + " J/m at t = " + std::to_string(sim.time()) + " s");
        break;
      }
      if (sim.time() >= next_row - eps_t) {
        out->series_row(sim, wall());
        while (next_row <= sim.time() + eps_t) next_row += cfg.series_interval;
      }
      if (sim.time() >= next_frame - eps_t || sim.time() >= cfg.end_time - eps_t) {
        out->frame(sim);
        std::ostringstream os;
        os << "t = " << sim.time() << " s, step " << sim.step_count() << ", dt = " << sim.dt() << " s ("
           << to_string(sim.dt_limit()) << "-limited), KE = " << sim.stats().kinetic_energy
           << " J/m, wall " << std::fixed << std::setprecision(1) << wall() << " s";
        out->log(os.str());
        while (next_frame <= sim.time() + eps_t) next_frame += cfg.output_interval;
      }
      if (opt.progress && wall() - last_progress > (tty ? 0.5 : 10.0)) {
        last_progress = wall();
        const double rate = sim.step_count() / std::max(wall(), 1e-9);
        const double eta = (cfg.end_time - sim.time()) / std::max(sim.time(), 1e-30) * wall();
        std::cerr << (tty ? "\r" : "") << "t = " << std::setprecision(4) << sim.time() << " / " << cfg.end_time
                  << " s  " << std::fixed << std::setprecision(0) << rate << " steps/s  ETA " << fmt_seconds(eta)
                  << std::defaultfloat << "    " << (tty ? "" : "\n") << std::flush;
      }
    }
    if (opt.progress && tty) std::cerr << "\n";
    std::ostringstream os;
    os << "finished: t = " << sim.time() << " s in " << sim.step_count() << " steps, " << std::fixed
       << std::setprecision(1) << wall() << " s wall, " << std::setprecision(0)
       << 1e9 * wall() / (static_cast<double>(sim.step_count()) * sim.particles().size()) << " ns per particle per step";
    out->log(os.str());
    out->flush_series();
    std::cerr << os.str() << "\n";
  } catch (const IoError& e) {
    std::cerr << "sedsph: " << e.what() << "; the run stopped\n";
    return kIoFailure;
  } catch (const CaseError& e) {
    std::cerr << "sedsph: " << e.what() << "\n";
    return kBadInput;
  }
  return kOk;
}

}  // namespace sedsph
