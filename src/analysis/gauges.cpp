#include "analysis/gauges.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "analysis/observables.hpp"
#include "core/kernel.hpp"

namespace sedsph {

std::string gauge_header(const Config& cfg, const GaugeConfig& g) {
  std::string h = "time";
  if (g.kind == GaugeKind::Point) return h + ",pressure,u,w,density\n";
  h += ",elevation";
  for (const auto& ph : cfg.phases) h += ",top_" + ph.name;
  return h + "\n";
}

bool interpolate_point(const Simulation& sim, const Vec& at, PointValues& v, double min_sum) {
  const Particles& p = sim.particles();
  const Config& c = sim.config();
  double sw = 0, sp = 0, su = 0, sz = 0, sr = 0;
  with_kernel(c.kernel, c.h(), [&](const auto& kernel) {
    const double reach2 = kernel.support() * kernel.support();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!p.is_fluid(i)) continue;
      const Vec d = p.pos[i] - at;
      const double r2 = dot(d, d);
      if (r2 >= reach2) continue;
      const double w = p.mass[i] / p.rho[i] * kernel.W(std::sqrt(r2));
      sw += w;
      sp += w * p.press[i];
      su += w * p.vel[i][0];
      sz += w * p.vel[i][kDim - 1];
      sr += w * p.rho[i];
    }
  });
  v.kernel_sum = sw;
  if (!(sw >= min_sum)) return false;
  v = {sp / sw, su / sw, sz / sw, sr / sw, sw};
  return true;
}

std::string gauge_row(const Simulation& sim, const GaugeConfig& g) {
  std::ostringstream r;
  r << std::setprecision(17) << sim.time() << std::setprecision(10);
  if (g.kind == GaugeKind::Point) {
    PointValues v;
    if (interpolate_point(sim, g.at, v, g.min_kernel_sum))
      r << "," << v.pressure << "," << v.u << "," << v.w << "," << v.density;
    else
      r << ",dry,dry,dry,dry";
    return r.str() + "\n";
  }
  const auto counts = fluid_neighbour_counts(sim);
  auto top_at = [&](const ParticleFilter& f) {
    const Profile prof = surface_profile(sim, f, counts);
    const double k = std::floor((g.x - prof.x0) / prof.bin);
    if (k < 0 || k >= static_cast<double>(prof.top.size())) return std::string("dry");
    const double z = prof.top[static_cast<std::size_t>(k)];
    if (!std::isfinite(z)) return std::string("dry");
    std::ostringstream s;
    s << std::setprecision(10) << z;
    return s.str();
  };
  r << "," << top_at(any_fluid());
  for (std::size_t k = 0; k < sim.config().phases.size(); ++k)
    r << "," << top_at(phase_is(static_cast<int>(k)));
  return r.str() + "\n";
}

}  // namespace sedsph
