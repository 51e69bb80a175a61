#include "solver/setup.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iterator>
#include <memory>

#include "geometry/shapes.hpp"
#include "io/case_file.hpp"

namespace sedsph {

double resolve_sound_speed(const Config& cfg) {
  if (cfg.sound_speed > 0) return cfg.sound_speed;
  double hswl = cfg.h_swl;
  if (hswl <= 0) {
    double zmin = HUGE_VAL, zmax = -HUGE_VAL;
    for (const auto& b : cfg.regions()) {
      if (b.hole) continue;
      zmin = std::min(zmin, b.min[1]);
      zmax = std::max(zmax, b.max[1]);
    }
    hswl = zmax - zmin;
  }
  const double c = cfg.sound_coef * std::sqrt(cfg.g() * hswl);
  if (!(c > 0))
    throw CaseError(cfg.source_file +
                    ": key 'numerics.sound_speed': cannot derive the sound speed from gravity "
                    "(g = 0): expected numerics.sound_speed > 0");
  return c;
}

namespace {

// The fluid particles that `inside` holds, removed (the walls are added after the fluid).
void remove_fluid_inside(Particles& p, std::vector<double>& width,
                         const std::function<bool(const Vec&)>& inside) {
  std::vector<std::uint8_t> drop(p.size(), 0);
  bool any = false;
  for (std::size_t i = 0; i < p.size(); ++i) any |= (drop[i] = inside(p.pos[i]));
  if (!any) return;
  p.remove_if_flagged(drop);
  std::size_t k = 0;
  for (std::size_t i = 0; i < width.size(); ++i)
    if (!drop[i]) width[k++] = width[i];
  width.resize(k);
}

void add_wall(Particles& p, const WallConfig& w, std::uint16_t wall, double rho_ref, int dim,
              const Config& cfg) {
  std::vector<Vec> pts = w.points;
  if (w.closed) pts.push_back(pts.front());
  // Sample each segment at a spacing that divides it exactly; vertices are shared.
  std::vector<Vec> xs, ns;
  // Per sample: at a right-angle corner whose layers part behind it (a tank's corner), the two
  // segments' normals in (before, after); else zero.
  std::vector<std::array<Vec, 2>> corner;
  const std::size_t nseg = pts.size() - 1;
  auto seg_normal = [&](std::size_t s) {
    const Vec t = (pts[s + 1] - pts[s]) * (1.0 / norm(pts[s + 1] - pts[s]));
    return Vec{{-t[1], t[0]}};  // left of the direction of travel
  };
  for (std::size_t s = 0; s < nseg; ++s) {
    const Vec a = pts[s], b = pts[s + 1];
    const int n = std::max(1, static_cast<int>(std::lround(norm(b - a) / w.spacing)));
    const Vec ns_ = seg_normal(s);
    for (int k = 0; k < n; ++k) {
      Vec nrm = ns_;
      std::array<Vec, 2> c{};
      const bool vertex = k == 0 && (s > 0 || w.closed);
      if (vertex) {  // shared vertex
        const Vec before = seg_normal(s > 0 ? s - 1 : nseg - 1);
        nrm = before + ns_;
        // the normals turn the way of travel (left) and are perpendicular: a convex fluid corner
        const double turn = before[0] * ns_[1] - before[1] * ns_[0];
        if (std::fabs(dot(before, ns_)) < 1e-9 && turn > 0) c = {before, ns_};
      }
      xs.push_back(a + (b - a) * (static_cast<double>(k) / n));
      ns.push_back(nrm * (1.0 / norm(nrm)));
      corner.push_back(c);
    }
  }
  // The open end of a wall is sampled too, unless periodicity maps it onto the start.
  const double period = cfg.domain.max[0] - cfg.domain.min[0];
  const bool seam = cfg.periodic_x &&
                    std::fabs(std::fabs(pts.back()[0] - pts.front()[0]) - period) < 1e-9 * period;
  if (!w.closed && !seam) {
    xs.push_back(pts.back());
    ns.push_back(seg_normal(nseg - 1));
    corner.emplace_back();
  }
  const double mass = rho_ref * std::pow(w.spacing, dim);
  auto add = [&](const Vec& x, const Vec& n, double off, int layer) {
    p.push(x, Vec{}, rho_ref, mass, Kind::Boundary, 0);
    const std::size_t i = p.size() - 1;
    p.layer[i] = static_cast<std::uint8_t>(layer);
    p.no_slip[i] = w.no_slip;
    p.wall[i] = wall;
    p.normal[i] = n;
    p.wall_dist[i] = off;
    p.spacing[i] = w.spacing;
  };
  for (int layer = 0; layer < w.layers; ++layer) {
    for (std::size_t k = 0; k < xs.size(); ++k) {
      const double off = layer * w.spacing;
      if (layer == 0 || norm(corner[k][0]) == 0) {
        add(xs[k] - ns[k] * off, ns[k], off, layer);
        continue;
      }
      // A corner's quadrant behind both walls, filled on the layers' lattice: layer l's shell
      // holds the 2l + 1 points -(a n1 + b n2) s with max(a, b) = l, each at its distance from
      // the corner (one particle on the mean normal left a hole that wide kernels leak through).
      const auto [n1, n2] = corner[k];
      for (int a = 0; a <= layer; ++a)
        for (int b = 0; b <= layer; ++b) {
          if (std::max(a, b) != layer) continue;
          const Vec d = (n1 * a + n2 * b) * w.spacing;
          add(xs[k] - d, d * (1.0 / norm(d)), norm(d), layer);
        }
    }
  }
}

// Hydrostatic start (MODEL.md §7): the pressure of each fluid particle is the weight of the
// fluid above it in its column; a sediment particle's background pressure is the water part.
// A particle's column is the fluid with x in [x_i - dx/2, x_i + dx/2), bounds shifted by a
// round-off tolerance: binning x by floor(x/dx) splits or merges lattice columns whose x sit on
// the bin edges (x/dx integral up to round-off), which gave merged columns up to three times
// their start pressure.
// width: each fluid particle's column width, dx on a square lattice, sqrt(2) dx on the staggered
// one (whose column then holds both of its interleaved sub-columns).
void hydrostatic_densities(Particles& p, const Config& cfg, const std::vector<TaitEOS>& eos,
                           const std::vector<double>& width) {
  const double g = -cfg.gravity[1];
  if (!(g > 0) || cfg.gravity[0] != 0.0) return;
  std::vector<std::size_t> fluid;  // by x
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.is_fluid(i)) fluid.push_back(i);
  if (fluid.empty()) return;
  std::sort(fluid.begin(), fluid.end(), [&](auto a, auto b) { return p.pos[a][0] < p.pos[b][0]; });
  const double tol = 1e-6 * cfg.dx;
  const bool compressed = cfg.start_mass == StartMass::Compressed;
  // the density a particle weighs with: its rest density, or with the compressed start its own
  auto weighing = [&](std::size_t j) {
    return compressed ? p.rho[j] : cfg.phases[p.phase[j]].rho0;
  };
  // weight per unit area of the column: the particle's area dx^2 over the column's width
  auto own = [&](std::size_t j) {
    const double w = width[j];
    return weighing(j) * g * (w == cfg.dx ? cfg.dx : cfg.dx * cfg.dx / w);
  };
  // The fluid particles of the column around x, as a range of `fluid`.
  auto column = [&](double x, double w) {
    auto at = [&](double v) {
      return std::lower_bound(fluid.begin(), fluid.end(), v,
                              [&](std::size_t j, double u) { return p.pos[j][0] < u; });
    };
    auto lo = at(x - 0.5 * w - tol), hi = at(x + 0.5 * w - tol);
    // a staggered block's first sub-column has no neighbour to its left: take the right one
    if (w != cfg.dx && lo == at(x - tol)) hi = at(x + w - tol);
    return std::pair{lo, hi};
  };
  std::vector<double> P(p.size(), 0.0), water(p.size(), 0.0);  // start pressure; its water part
  // With the compressed start twice: the weight above from the rest densities, then from the
  // densities that weight gives (the second pass changes P by the fluid's compression P/(rho c^2)).
  for (int pass = 0; pass < (compressed ? 2 : 1); ++pass) {
    for (std::size_t i : fluid) {
      const auto [lo, hi] = column(p.pos[i][0], width[i]);
      double weight = 0.5 * own(i), water_weight = 0;
      for (auto it = lo; it != hi; ++it) {
        const std::size_t j = *it;
        if (p.pos[j][1] <= p.pos[i][1]) continue;
        weight += own(j);
        if (!cfg.phases[p.phase[j]].is_sediment()) water_weight += own(j);
      }
      P[i] = weight;
      water[i] = water_weight;
    }
    for (std::size_t i : fluid) {
      if (cfg.phases[p.phase[i]].is_sediment()) p.p_background[i] = water[i];
      p.rho[i] = eos[p.phase[i]].density(std::max(0.0, P[i] - p.p_background[i]));
      p.rho0[i] = p.rho[i];
    }
  }
  // numerics.start_mass = "compressed": the mass of a particle is its density times its lattice
  // cell, so that the volumes m/rho tile the blocks. With the rest mass rho0 dx^dim (MODEL.md §1)
  // on the uncompressed lattice the density exceeds the particles' number density by the
  // compression, a mismatch that continuity keeps, and the symmetric pressure term then needs a
  // pressure gradient steeper by about three times the compression to hold a column at rest
  // (2-3 % in the hydrostatic tank; docs/VALIDATION.md).
  if (compressed)
    for (std::size_t i : fluid) p.mass[i] = p.rho[i] * std::pow(cfg.dx, kDim);
  if (cfg.boundary != BoundaryMethod::Dynamic) return;
  // Dynamic boundary particles hold the fluid up by their own pressure: started at rho0 they
  // must first be compressed by the fluid falling onto them, which sets the tank sloshing. Each
  // starts at the pressure of the fluid above it in its column (the nearest fluid column within
  // three spacings, for the outer layers of side walls), extended hydrostatically below the
  // column's lowest particle.
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.is_fluid(i)) continue;
    const double xb = p.pos[i][0], zb = p.pos[i][1];
    auto near = std::lower_bound(fluid.begin(), fluid.end(), xb,
                                 [&](std::size_t j, double v) { return p.pos[j][0] < v; });
    double xc = HUGE_VAL;  // x of the nearest fluid particle
    if (near != fluid.end()) xc = p.pos[*near][0];
    if (near != fluid.begin() && xb - p.pos[*std::prev(near)][0] < std::fabs(xc - xb))
      xc = p.pos[*std::prev(near)][0];
    if (!(std::fabs(xc - xb) <= 3.0 * cfg.dx + tol)) continue;
    const auto [lo, hi] = column(std::fabs(xc - xb) < 0.5 * cfg.dx ? xb : xc, cfg.dx);
    double weight = 0, zlow = HUGE_VAL, rho_low = 0;
    for (auto it = lo; it != hi; ++it) {
      const std::size_t j = *it;
      if (p.pos[j][1] > zb) weight += own(j);
      if (p.pos[j][1] < zlow) {
        zlow = p.pos[j][1];
        rho_low = weighing(j);
      }
    }
    const double below = zlow - 0.5 * cfg.dx - zb;
    if (below > 0) weight += rho_low * g * below;
    p.rho[i] = eos[p.phase[i]].density(weight);
    p.rho0[i] = p.rho[i];
    if (compressed)
      p.mass[i] = p.rho[i] * std::pow(p.spacing[i], kDim);  // as the fluid's: m/rho is its cell
  }
}

}  // namespace

Particles create_particles(const Config& cfg, const std::vector<TaitEOS>& eos) {
  Particles p;
  // The optional fields that only some cases keep are sized by the solver (Simulation::init):
  // reserved here for every particle they would raise the set-up's peak memory.
  p.keep_lagged_sps(false);
  p.keep_lagged_rheology(false);
  p.keep_viscous_guess(false);
  p.keep_pore_state(false);
  const std::size_t expected = estimate_particles(cfg);
  p.reserve(expected + 16);
  std::vector<double> width;  // each fluid particle's column width (hydrostatic_densities)
  bool shaped_before = false;
  for (const auto& b : cfg.regions()) {
    // A shape's point test (a box's is its own lattice's extent).
    std::function<bool(const Vec&)> inside;
    if (b.shape == Shape::Box) {
      inside = [&b](const Vec& x) {
        return x[0] > b.min[0] && x[0] < b.max[0] && x[1] > b.min[1] && x[1] < b.max[1];
      };
    } else if (b.shape == Shape::Polygon) {
      inside = [poly = std::make_shared<geometry::Polygon>(b.points)](const Vec& x) {
        return poly->contains(x);
      };
    } else if (b.shape == Shape::Circle) {
      inside = [d = geometry::Disc{b.centre, b.radius}](const Vec& x) { return d.contains(x); };
    } else {
      inside = [r = geometry::ProfileRegion{b.points, b.shape == Shape::BelowProfile, b.limit}](
                   const Vec& x) { return r.contains(x); };
    }
    // The region replaces the fluid of the regions before it where they overlap (boxes do not
    // overlap each other: the reader checks it).
    if (b.shape != Shape::Box || shaped_before) remove_fluid_inside(p, width, inside);
    shaped_before |= b.shape != Shape::Box;
    if (b.hole) continue;
    const auto& ph = cfg.phases[b.phase_index];
    const double mass = ph.rho0 * std::pow(cfg.dx, kDim);
    auto add = [&](const Vec& x, double column_width) {
      p.push(x, b.velocity, ph.rho0, mass, Kind::Fluid, static_cast<std::uint8_t>(b.phase_index));
      width.resize(p.size(), 0.0);
      width.back() = column_width;
    };
    if (b.shape != Shape::Box) {  // on the case's lattice, (i + 1/2) dx from the origin
      const long i0 = std::lround(std::floor(b.min[0] / cfg.dx)) - 1,
                 i1 = std::lround(std::ceil(b.max[0] / cfg.dx)) + 1;
      const long k0 = std::lround(std::floor(b.min[1] / cfg.dx)) - 1,
                 k1 = std::lround(std::ceil(b.max[1] / cfg.dx)) + 1;
      for (long k = k0; k <= k1; ++k)
        for (long i = i0; i <= i1; ++i) {
          const Vec x{
              {(static_cast<double>(i) + 0.5) * cfg.dx, (static_cast<double>(k) + 0.5) * cfg.dx}};
          if (inside(x) && cfg.domain.contains(x)) add(x, cfg.dx);
        }
      continue;
    }
    if (b.lattice == Lattice::Staggered) {  // (config.hpp: SPHysics2D's BCC start)
      const double s = std::sqrt(2.0) * cfg.dx, tol = 1e-9 * cfg.dx;
      for (int k = 0; b.min[1] + (k + 1) * 0.5 * s <= b.max[1] + tol; ++k)
        for (int i = 0;; ++i) {
          const double x = b.min[0] + (k % 2 == 0 ? 0.5 + i : i) * s;
          if (x > b.max[0] + tol) break;
          add(Vec{{x, b.min[1] + (k + 1) * 0.5 * s}}, s);
        }
      continue;
    }
    const int nx = static_cast<int>(std::floor((b.max[0] - b.min[0]) / cfg.dx + 1e-9));
    const int nz = static_cast<int>(std::floor((b.max[1] - b.min[1]) / cfg.dx + 1e-9));
    for (int iz = 0; iz < nz; ++iz)
      for (int ix = 0; ix < nx; ++ix)
        add(Vec{{b.min[0] + (ix + 0.5) * cfg.dx, b.min[1] + (iz + 0.5) * cfg.dx}}, cfg.dx);
  }
  for (std::size_t w = 0; w < cfg.walls.size(); ++w)
    add_wall(
        p, cfg.walls[w],
        cfg.walls[w].moving || !cfg.walls[w].name.empty() ? static_cast<std::uint16_t>(w + 1) : 0,
        cfg.phases[0].rho0, kDim, cfg);
  for (std::size_t i = 0; i < p.size(); ++i) p.id[i] = static_cast<std::uint32_t>(i);
  width.resize(p.size(), 0.0);
  if (cfg.hydrostatic_init) hydrostatic_densities(p, cfg, eos, width);
  p.shrink_to_fit();
  return p;
}

}  // namespace sedsph
