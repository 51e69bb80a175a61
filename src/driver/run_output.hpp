// A run's output directory as the run writes it: frames and their PVD series, profiles,
// series.csv, run.log, checkpoints (every file atomic: io/atomic_file.hpp). Used by
// driver/run.cpp only.
#pragma once
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/gauges.hpp"
#include "analysis/observables.hpp"
#include "analysis/wall_loads.hpp"
#include "io/atomic_file.hpp"
#include "io/case_file.hpp"
#include "io/checkpoint.hpp"
#include "io/vtu.hpp"
#include "solver/simulation.hpp"

namespace sedsph {

inline std::string frame_name(std::size_t k) {
  std::ostringstream name;
  name << "frame_" << std::setw(5) << std::setfill('0') << k;
  return name.str();
}

class RunOutput {
 public:
  RunOutput(const Config& cfg, std::string dir) : cfg_(cfg), dir_(std::move(dir)) {
    make_directories(dir_ + "/frames");
    make_directories(dir_ + "/profiles");
    eps_t_ = 1e-12 * cfg.end_time;
    for (const auto& g : cfg.gauges)
      gauges_.push_back({dir_ + "/gauges/" + g.name + ".csv", gauge_header(cfg, g), g.interval,
                         [&g](const Simulation& sim) { return gauge_row(sim, g); }});
    if (!gauges_.empty()) make_directories(dir_ + "/gauges");
    // the named walls' loads: forces.csv, a row per series row
    for (const auto& w : cfg.walls)
      if (!w.name.empty()) {
        gauges_.push_back({dir_ + "/forces.csv", forces_header(cfg), cfg.series_interval,
                           [](const Simulation& sim) { return forces_row(sim); }});
        break;
      }
    make_directories(dir_ + "/checkpoints");
    log_.open(dir_ + "/run.log", std::ios::app);
    if (!log_) throw IoError("cannot write " + dir_ + "/run.log");
    write_file_atomic(dir_ + "/config.toml", to_toml(cfg));
    std::ostringstream h;
    h << "time,step,dt,dt_limit,kinetic_energy";
    for (const auto& ph : cfg.phases) h << ",mass_" << ph.name;
    h << ",max_speed,n_fluid,n_boundary,n_escaped,front_x";
    current_ = std::isfinite(cfg.target_velocity);
    if (current_) h << ",body_force_x";  // (the current's controller: physics.target_velocity)
    h << ",wall_seconds\n";
    header_ = h.str();
    // The front is that of the water when there is water and sediment, else of all the fluid.
    bool any_water = false, any_sediment = false;
    for (const auto& ph : cfg.phases) (ph.is_sediment() ? any_sediment : any_water) = true;
    if (any_water && any_sediment) {
      std::vector<bool> water;
      for (const auto& ph : cfg.phases) water.push_back(!ph.is_sediment());
      front_filter_ = [water](const Particles& p, std::size_t i) {
        return p.is_fluid(i) && water[p.phase[i]];
      };
    }
  }

  // Continue a restarted run: keep the rows and frames written up to the checkpoint and delete
  // any written after it, so the series and the frame list have neither gaps nor duplicates.
  void resume(const RunState& s) {
    {  // the header and the checkpoint's rows, streamed into the new file
      std::ifstream in(dir_ + "/series.csv");
      AtomicFile out(dir_ + "/series.csv");
      std::string line;
      std::getline(in, line);
      out.write(header_);
      for (std::uint64_t k = 0; k < s.series_rows && std::getline(in, line); ++k) {
        out.write(line);
        out.put('\n');
        ++nrows_;
      }
      if (nrows_ != s.series_rows)
        throw IoError(dir_ + "/series.csv has " + std::to_string(nrows_) +
                      " rows, the checkpoint expects " + std::to_string(s.series_rows));
      out.commit();
      series_started_ = true;
    }
    frames_ = s.frames;
    std::error_code ec;
    for (std::size_t k = frames_.size();; ++k) {
      const bool had = std::filesystem::remove(dir_ + "/frames/" + frame_name(k) + ".vtu", ec);
      std::filesystem::remove(dir_ + "/profiles/" + frame_name(k) + ".csv", ec);
      if (!had) break;
    }
    std::filesystem::remove(dir_ + "/frames/blowup.vtu", ec);
    std::filesystem::remove(dir_ + "/frames/interrupted.vtu", ec);
    write_file_atomic(dir_ + "/frames.pvd", pvd_document(frames_));
    for (auto& g : gauges_) resume_gauge(g, s.time);
    flush_series();
  }

  // A row of each gauge (and of forces.csv) whose time has come (its first at t = 0), every
  // `interval` after.
  void gauge_rows(const Simulation& sim) {
    for (auto& g : gauges_)
      if (sim.time() >= g.next - eps_t_) {
        g.pending += g.row(sim);
        while (g.next <= sim.time() + eps_t_) g.next += g.interval;
      }
  }

  void log(const std::string& line) {
    log_ << line << "\n";
    log_.flush();
    if (!log_) throw IoError("cannot write " + dir_ + "/run.log");
  }

  void series_row(const Simulation& sim, double wall) {
    const Stats s = sim.stats();
    std::ostringstream r;
    r << std::setprecision(10) << sim.time() << "," << sim.step_count() << "," << sim.dt() << ","
      << to_string(sim.dt_limit()) << "," << s.kinetic_energy;
    for (double m : s.mass_per_phase) r << "," << std::setprecision(17) << m;
    r << std::setprecision(10) << "," << s.max_speed << "," << s.fluid << "," << s.boundary << ","
      << sim.escaped() << "," << front_position(sim, front_filter_);
    if (current_) r << "," << std::setprecision(17) << sim.body_force()[0] << std::setprecision(10);
    r << "," << wall << "\n";
    pending_ += r.str();
    ++nrows_;
  }

  void frame(const Simulation& sim) {
    const std::string base = frame_name(frames_.size());
    write_vtu(dir_ + "/frames/" + base + ".vtu", sim.particles(), sim.time());
    frames_.push_back({sim.time(), "frames/" + base + ".vtu"});
    write_file_atomic(dir_ + "/frames.pvd", pvd_document(frames_));
    write_profiles(sim, base);
    flush_series();
  }

  // The state of a failed run, for inspection; not part of the frame list.
  void blowup_frame(const Simulation& sim) {
    write_vtu(dir_ + "/frames/blowup.vtu", sim.particles(), sim.time());
  }
  // The state at an interruption, outside the frame list so that the restarted run numbers its
  // frames as the uninterrupted one (the restart deletes it).
  void interrupt_frame(const Simulation& sim) {
    write_vtu(dir_ + "/frames/interrupted.vtu", sim.particles(), sim.time());
    flush_series();
  }

  // series.csv and the gauges' files, each rewritten with its rows since the last flush appended.
  void flush_series() {
    append_rows(dir_ + "/series.csv", header_, pending_, series_started_);
    for (auto& g : gauges_) append_rows(g.path, g.header, g.pending, g.started);
  }

  // A checkpoint named by its step; the two newest are kept.
  std::string checkpoint(const Simulation& sim, RunState& s) {
    s.series_rows = nrows_;
    s.frames = frames_;
    std::ostringstream name;
    name << dir_ << "/checkpoints/ckpt_" << std::setw(10) << std::setfill('0') << sim.step_count()
         << ".bin";
    write_checkpoint(name.str(), sim.particles(), s,
                     &sim.list_built_at());  // (the restart rebuilds the list as it is now)
    auto all = list_checkpoints(dir_);
    std::error_code ec;
    for (std::size_t k = 2; k < all.size(); ++k) std::filesystem::remove(all[k], ec);
    return name.str();
  }

  // Checkpoint files of a run directory, newest first.
  static std::vector<std::string> list_checkpoints(const std::string& dir) {
    std::vector<std::string> files;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(dir + "/checkpoints", ec)) {
      const std::string n = e.path().filename().string();
      if (n.rfind("ckpt_", 0) == 0 && e.path().extension() == ".bin")
        files.push_back(e.path().string());
    }
    std::sort(files.rbegin(), files.rend());
    return files;
  }

 private:
  // Top of each phase (and of its motionless part) on bins of width dx, for the analysis tools.
  void write_profiles(const Simulation& sim, const std::string& base) {
    std::vector<Profile> cols;
    std::ostringstream h;
    h << "x";
    const auto counts = fluid_neighbour_counts(sim);
    for (std::size_t k = 0; k < cfg_.phases.size(); ++k) {
      cols.push_back(surface_profile(sim, phase_is(static_cast<int>(k)), counts));
      h << ",top_" << cfg_.phases[k].name;
      if (cfg_.phases[k].is_sediment()) {
        cols.push_back(surface_profile(
            sim, phase_slower_than(static_cast<int>(k), cfg_.bed_speed_threshold), counts));
        h << ",bed_" << cfg_.phases[k].name;
      }
      if (sim.particles().pore_state && cfg_.phases[k].pore_pressure) {
        const ParticleFilter in = phase_is(static_cast<int>(k));
        cols.push_back(base_value_profile(sim, in, sim.particles().p_excess));
        h << ",pe_base_" << cfg_.phases[k].name;
        cols.push_back(mean_value_profile(sim, in, sim.particles().phi));
        h << ",phi_mean_" << cfg_.phases[k].name;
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
  std::string header_, pending_;  // the series' header; its rows not yet in the file
  std::uint64_t nrows_ = 0;
  bool series_started_ = false;  // series.csv holds the header and the rows before pending_
  bool current_ = false;         // series.csv carries the controller's body force
  // A gauge's file (or forces.csv), its rows since the last flush and its next time.
  struct GaugeFile {
    std::string path, header;
    double interval;
    std::function<std::string(const Simulation&)> row;
    std::string pending{};
    bool started = false;
    double next = 0;
  };
  std::vector<GaugeFile> gauges_;
  double eps_t_ = 0;

  // A CSV file rewritten atomically with `pending` appended (the header first if not `started`):
  // the rows already written are copied from the file, not kept in memory (a long run has many
  // thousands).
  static void append_rows(const std::string& path, const std::string& header, std::string& pending,
                          bool& started) {
    if (started && pending.empty()) return;
    AtomicFile out(path);
    if (!started) {
      out.write(header);
    } else {
      std::ifstream in(path, std::ios::binary);
      if (!in) throw IoError("cannot read " + path);
      char chunk[1 << 14];
      while (in.read(chunk, sizeof chunk) || in.gcount() > 0)
        out.write(chunk, static_cast<std::size_t>(in.gcount()));
    }
    out.write(pending);
    out.commit();
    pending.clear();
    started = true;
  }
  // A restart: the rows up to the checkpoint's time t kept (their times have 17 digits: exact),
  // and the gauge's schedule replayed up to t as the run made it.
  void resume_gauge(GaugeFile& g, double t) {
    std::ifstream in(g.path);
    AtomicFile out(g.path);
    out.write(g.header);
    std::string line;
    std::getline(in, line);  // (the header)
    while (std::getline(in, line)) {
      if (!(std::strtod(line.c_str(), nullptr) <= t)) break;
      out.write(line);
      out.put('\n');
    }
    out.commit();
    g.started = true;
    g.next = 0;
    while (g.next <= t + eps_t_) g.next += g.interval;
  }
  std::vector<PvdEntry> frames_;
  ParticleFilter front_filter_ = any_fluid();
};

}  // namespace sedsph
