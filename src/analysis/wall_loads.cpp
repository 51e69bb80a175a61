#include "analysis/wall_loads.hpp"

#include <iomanip>
#include <sstream>

namespace sedsph {

std::vector<std::vector<WallLoad>> wall_loads(const Simulation& sim) {
  const Config& c = sim.config();
  const Particles& p = sim.particles();
  const std::size_t np = c.phases.size();
  std::vector<int> slot(c.walls.size(), -1);
  std::vector<std::vector<WallLoad>> out;
  for (std::size_t w = 0; w < c.walls.size(); ++w)
    if (!c.walls[w].name.empty()) {
      slot[w] = static_cast<int>(out.size());
      out.emplace_back(np + 1);
    }
  const std::vector<Vec>& f = sim.wall_force();
  if (f.size() != p.size() * np) return out;  // (no named wall)
  for (std::size_t j = 0; j < p.size(); ++j) {
    if (p.kind[j] != Kind::Boundary || p.wall[j] == 0) continue;
    const int k = slot[p.wall[j] - 1];
    if (k < 0) continue;
    const Vec arm = p.pos[j] - c.walls[p.wall[j] - 1].moment_about;
    for (std::size_t ph = 0; ph < np; ++ph) {
      const Vec& fj = f[j * np + ph];
      const double m = arm[0] * fj[kDim - 1] - arm[kDim - 1] * fj[0];
      for (WallLoad* l : {&out[k][0], &out[k][1 + ph]}) {
        l->force += fj;
        l->moment += m;
      }
    }
  }
  return out;
}

std::string forces_header(const Config& cfg) {
  std::string h = "time";
  for (const auto& w : cfg.walls) {
    if (w.name.empty()) continue;
    h += "," + w.name + "_fx," + w.name + "_fz," + w.name + "_moment";
    if (cfg.phases.size() > 1)
      for (const auto& ph : cfg.phases)
        h += "," + w.name + "_fx_" + ph.name + "," + w.name + "_fz_" + ph.name + "," + w.name +
             "_moment_" + ph.name;
  }
  return h + "\n";
}

std::string forces_row(const Simulation& sim) {
  std::ostringstream r;
  r << std::setprecision(17) << sim.time() << std::setprecision(10);
  const bool per_phase = sim.config().phases.size() > 1;
  for (const auto& wall : wall_loads(sim))
    for (std::size_t k = 0; k < (per_phase ? wall.size() : 1); ++k)
      r << "," << wall[k].force[0] << "," << wall[k].force[kDim - 1] << "," << wall[k].moment;
  return r.str() + "\n";
}

}  // namespace sedsph
