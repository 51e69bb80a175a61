#include "analysis/gauges.hpp"

#include <array>
#include <cmath>
#include <iomanip>
#include <sstream>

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

double surface_on_line(const Simulation& sim, double x, int phase) {
  const Particles& p = sim.particles();
  const Config& c = sim.config();
  double top = NAN;
  with_kernel(c.kernel, c.h(), [&](const auto& kernel) {
    const double reach = kernel.support();
    // the particles within a support of the line, once (x distance, z, volume)
    std::vector<std::array<double, 3>> near;
    double zmax = -HUGE_VAL;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!p.is_fluid(i) || (phase >= 0 && p.phase[i] != phase)) continue;
      const double dx = p.pos[i][0] - x;
      if (std::fabs(dx) >= reach) continue;
      near.push_back({dx, p.pos[i][kDim - 1], p.mass[i] / p.rho[i]});
      zmax = std::max(zmax, p.pos[i][kDim - 1]);
    }
    if (near.empty()) return;
    auto sum = [&](double z) {
      double s = 0;
      for (const auto& [dx, zj, v] : near) {
        const double r2 = dx * dx + (zj - z) * (zj - z);
        if (r2 < reach * reach) s += v * kernel.W(std::sqrt(r2));
      }
      return s;
    };
    // down from above the highest particle in steps of dx/8 to the first kernel sum of 1/2
    const double dz = c.dx / 8;
    double z = zmax + reach, above = sum(z);
    for (; z > zmax - 4 * reach; z -= dz) {
      const double here = sum(z - dz);
      if (here >= 0.5) {  // the crossing, linear between the two samples
        top = z - dz * (0.5 - above) / (here - above);
        return;
      }
      above = here;
    }
  });
  return top;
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
  auto top = [&](int phase) {
    const double z = surface_on_line(sim, g.x, phase);
    if (!std::isfinite(z)) return std::string("dry");
    std::ostringstream s;
    s << std::setprecision(10) << z;
    return s.str();
  };
  r << "," << top(-1);
  for (std::size_t k = 0; k < sim.config().phases.size(); ++k) r << "," << top(static_cast<int>(k));
  return r.str() + "\n";
}

}  // namespace sedsph
