#include "io/case_file.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "geometry/shapes.hpp"
#include "io/case_keys.hpp"
#include "io/case_reader.hpp"

namespace sedsph {

namespace {

using namespace case_reading;

void apply_override(toml::table& root, const std::string& item) {
  const auto eq = item.find('=');
  if (eq == std::string::npos || eq == 0)
    throw CaseError("--set " + item + ": expected dotted.key=value");
  const std::string path = item.substr(0, eq);
  toml::table snippet;
  try {
    snippet = toml::parse("v = " + item.substr(eq + 1), std::string("--set ") + path);
  } catch (const toml::parse_error& e) {
    throw CaseError("--set " + item +
                    ": the value is not valid TOML: " + std::string(e.description()));
  }
  toml::table* t = &root;
  std::string::size_type start = 0;
  for (;;) {
    const auto dot = path.find('.', start);
    const std::string part =
        path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (dot == std::string::npos) {
      t->insert_or_assign(part, *snippet.get("v"));
      return;
    }
    toml::node* next = t->get(part);
    if (!next) {
      t->insert(part, toml::table{});
      next = t->get(part);
    }
    start = dot + 1;
    if (next->is_array()) {  // arrays of tables take an index: fluid.0.min=[...]
      const auto dot2 = path.find('.', start);
      const std::string idx =
          path.substr(start, dot2 == std::string::npos ? std::string::npos : dot2 - start);
      const toml::array& arr = *next->as_array();
      std::size_t k = 0;
      try {
        k = std::stoul(idx);
      } catch (...) {
        k = arr.size();
      }
      if (k >= arr.size() || !arr.get(k)->is_table() || dot2 == std::string::npos)
        throw CaseError("--set " + item + ": '" + part + "." + idx + "' is not one of the [[" +
                        part + "]] tables (0-based)");
      next = next->as_array()->get(k);
      start = dot2 + 1;
    }
    if (!next->is_table()) throw CaseError("--set " + item + ": '" + part + "' is not a table");
    t = next->as_table();
  }
}

double polyline_length(const std::vector<Vec>& pts, bool closed) {
  double L = 0;
  for (std::size_t k = 0; k + 1 < pts.size(); ++k) L += norm(pts[k + 1] - pts[k]);
  if (closed && pts.size() > 2) L += norm(pts.front() - pts.back());
  return L;
}

// One plain table: its keys (io/case_keys_*.cpp), then the checks across its keys.
template <class S, class Checks>
void read_table(Reader& root, const toml::table& top, const case_keys::Table<S>& t, S& s,
                const Config& cfg, const std::string& file, Checks&& checks) {
  static const toml::table empty;
  Reader r(subtable(root, t.name, t.required, empty), t.name, file, top.get(t.name));
  case_keys::read_keys(t, r, s, cfg);
  checks(r);
}
template <class S>
void read_table(Reader& root, const toml::table& top, const case_keys::Table<S>& t, S& s,
                const Config& cfg, const std::string& file) {
  read_table(root, top, t, s, cfg, file, [](Reader&) {});
}

void check_domain(Reader& r, const Config& cfg) {
  for (int k = 0; k < kDim; ++k)
    if (!(cfg.domain.max[k] > cfg.domain.min[k]))
      r.fail(r.node("max"), "max", "expected max > min in every direction");
}

void check_numerics(Reader& r, const Config& cfg) {
  // The implicit update solves the laminar term only: a yield stress outside it would keep its
  // explicit stability bound while the implicit step lifts that bound.
  if (cfg.yield_term == YieldTerm::StressDivergence &&
      cfg.viscous_update == ViscousUpdate::Implicit)
    r.fail(r.node("yield_term"), "yield_term",
           "\"stress_divergence\" needs numerics.viscous_update = \"explicit\" (the implicit "
           "update solves the laminar term only)");
  // (the implicit solve sits between the symplectic step's kick and drift)
  const bool one_evaluation = cfg.integrator != Integrator::Symplectic;
  const std::string name = cfg.integrator == Integrator::Verlet ? "\"verlet\"" : "\"leapfrog\"";
  if (one_evaluation && cfg.viscous_update == ViscousUpdate::Implicit)
    r.fail(r.node("integrator"), "integrator",
           name + " needs numerics.viscous_update = \"explicit\"");
  // (its one drift has no half step for XSPH to act in alone)
  if (one_evaluation && cfg.xsph > 0 && cfg.xsph_stages == XsphStages::Predictor)
    r.fail(r.node("integrator"), "integrator",
           name + " needs numerics.xsph_stages = \"both\" (it has no half step)");
}

void read_phases(Reader& root, Config& cfg, const std::string& file) {
  std::set<std::string> names;
  for (const toml::table* t : table_array(root, "phase")) {
    Reader r(*t, "phase", file, t);
    PhaseConfig p;
    case_keys::read_keys(case_keys::phase_table(), r, p, cfg);
    if (!names.insert(p.name).second)
      r.fail(r.node("name"), "name", "phase \"" + p.name + "\" is defined twice");
    cfg.phases.push_back(p);
  }
  if (cfg.phases.empty())
    root.fail(nullptr, "phase", "missing: at least one [[phase]] table is required");
  if (cfg.phases.size() > 250) root.fail(root.node("phase"), "phase", "at most 250 phases");
  // The pore pressure drains into a clear liquid (docs/MODEL_PORE_PRESSURE.md, PP-8): without one
  // (a dry case) it could only build up.
  bool liquid = false;
  for (const auto& p : cfg.phases) liquid |= !p.is_sediment();
  const auto tables = table_array(root, "phase");
  for (std::size_t k = 0; k < cfg.phases.size(); ++k)
    if (cfg.phases[k].pore_pressure && cfg.phases[k].friction == Friction::MuIv && !liquid) {
      Reader r(*tables[k], "phase", file, tables[k]);
      r.fail(r.node("pore_pressure"), "pore_pressure",
             "needs a Newtonian [[phase]] (the pore liquid it drains into); a dry case has none");
    }
}

// The index of the [[phase]] named `name` (given by `key`), or a case error.
int phase_index(Reader& r, const Config& cfg, const std::string& key, const std::string& name) {
  const auto phase = std::find_if(cfg.phases.begin(), cfg.phases.end(),
                                  [&](const PhaseConfig& p) { return p.name == name; });
  if (phase == cfg.phases.end()) r.fail(r.node(key), key, "no [[phase]] is named \"" + name + "\"");
  return static_cast<int>(phase - cfg.phases.begin());
}

// physics.body_force_phases names phases of the case, each once.
void check_body_force_phases(const toml::table& top, const Config& cfg, const std::string& file) {
  const toml::table* t = top["physics"].as_table();
  if (!t || cfg.body_force_phases.empty()) return;
  Reader r(*t, "physics", file, t);
  std::set<std::string> seen;
  for (const auto& name : cfg.body_force_phases) {
    phase_index(r, cfg, "body_force_phases", name);
    if (!seen.insert(name).second)
      r.fail(r.node("body_force_phases"), "body_force_phases",
             "phase \"" + name + "\" is listed twice");
  }
}

// numerics.pressure_gradient's default: Grenier's pressure term, the partner of his continuity
// form, where phases of different density meet; the paper's printed P-10 (symmetric) otherwise
// (docs/VALIDATION.md).
void resolve_pressure_gradient(Config& cfg) {
  bool density_jump = false;
  for (const auto& ph : cfg.phases) density_jump |= ph.rho0 != cfg.phases.front().rho0;
  cfg.pressure_gradient = cfg.continuity == ContinuityForm::Grenier && density_jump
                              ? PressureForm::Grenier
                              : PressureForm::Symmetric;
}

// With a sediment phase the lagged gradient's force pass sums only the gradient's symmetric part
// and the concentration's kernel sums.
void check_lagged_gradient(const Config& cfg, const toml::node* gradient_node,
                           const std::string& file) {
  bool any_sediment = false;
  for (const auto& ph : cfg.phases) any_sediment |= ph.is_sediment();
  if (cfg.velocity_gradient != GradientTiming::Lagged || !any_sediment) return;
  auto fail = [&](const std::string& why) {
    throw CaseError(where(gradient_node, file) +
                    ": key 'numerics.velocity_gradient': \"lagged\" with a sediment phase " + why);
  };
  if (cfg.gradient_correction)
    fail("needs numerics.gradient_correction = false (the force pass sums no moment)");
  if (cfg.yield_term == YieldTerm::StressDivergence)
    fail("needs numerics.yield_term = \"pair_viscosity\"");
  if (cfg.viscous_update == ViscousUpdate::Implicit && cfg.implicit.picard > 0)
    fail("needs implicit.picard = 0 (a re-evaluation would need the current gradient)");
}

// A shape's bounding box into min, max, after its own checks (a polygon that crosses itself is
// refused by Boost.Geometry's validity test); it must lie in the domain.
void shape_bounds(Reader& r, const Config& cfg, BlockConfig& b) {
  const char* key = "min";
  Box box{b.min, b.max};
  try {
    if (b.shape == Shape::Polygon) {
      key = r.has("points") ? "points" : "points_file";
      box = geometry::Polygon(b.points).bounds();
    } else if (b.shape == Shape::Circle) {
      key = "radius";
      box = geometry::Disc{b.centre, b.radius}.bounds();
    }
  } catch (const std::invalid_argument& e) {
    r.fail(r.node(key), key, e.what());
  }
  b.min = box.min;
  b.max = box.max;
  if (!cfg.domain.contains(b.min) || !cfg.domain.contains(b.max))
    r.fail(r.node(key), key, "the region lies (partly) outside the [domain] box");
}

void read_blocks(Reader& root, Config& cfg, const std::string& file) {
  for (const toml::table* t : table_array(root, "fluid")) {
    Reader r(*t, "fluid", file, t);
    BlockConfig b;
    b.line = r.line();
    case_keys::read_keys(case_keys::fluid_table(), r, b, cfg);
    if (!b.hole) b.phase_index = phase_index(r, cfg, "phase", b.phase);
    if (b.shape == Shape::Box)
      for (int k = 0; k < kDim; ++k)
        if (!(b.max[k] - b.min[k] >= cfg.dx))
          r.fail(r.node("max"), "max",
                 "expected a block at least dx wide in every direction (max - min >= dx)");
    shape_bounds(r, cfg, b);
    cfg.blocks.push_back(b);
  }
  if (cfg.blocks.empty() && cfg.beds.empty())
    root.fail(nullptr, "fluid", "missing: at least one [[fluid]] region (or [[bed]]) is required");
  for (std::size_t a = 0; a < cfg.blocks.size(); ++a)
    for (std::size_t b = a + 1; b < cfg.blocks.size(); ++b) {
      const auto &A = cfg.blocks[a], &B = cfg.blocks[b];
      if (A.shape != Shape::Box || B.shape != Shape::Box || A.hole || B.hole) continue;
      bool overlap = true;
      for (int k = 0; k < kDim; ++k)
        overlap =
            overlap && (std::min(A.max[k], B.max[k]) - std::max(A.min[k], B.min[k]) > 0.5 * cfg.dx);
      if (overlap)
        throw CaseError(file + ":" + std::to_string(B.line) +
                        ": key 'fluid': this block overlaps the block of line " +
                        std::to_string(A.line) + " (blocks must not share particles)");
    }
}

void read_beds(Reader& root, Config& cfg, const std::string& file) {
  for (const toml::table* t : table_array(root, "bed")) {
    Reader r(*t, "bed", file, t);
    BedConfig d;
    d.line = r.line();
    case_keys::read_keys(case_keys::bed_table(), r, d, cfg);
    const char* key = r.has("profile") ? "profile" : "profile_file";
    try {
      geometry::ProfileRegion::check(d.profile);
    } catch (const std::invalid_argument& e) {
      r.fail(r.node(key), key, e.what());
    }
    d.phase_index = phase_index(r, cfg, "phase", d.phase);
    if (!d.above_phase.empty()) d.above_index = phase_index(r, cfg, "above_phase", d.above_phase);
    for (const Vec& p : d.profile) {
      if (!(p[1] > d.bottom))
        r.fail(r.node("bottom"), "bottom", "a profile point lies at or below it");
      if (!cfg.domain.contains(p))
        r.fail(r.node(key), key, "a profile point lies outside the [domain] box");
    }
    if (!(d.bottom >= cfg.domain.min[1]))
      r.fail(r.node("bottom"), "bottom", "below the [domain] box");
    if (!d.above_phase.empty() && !(d.level <= cfg.domain.max[1]))
      r.fail(r.node("level"), "level", "above the [domain] box");
    cfg.beds.push_back(d);
  }
}

// A name that becomes a file's (gauges/NAME.csv) or a column's (forces.csv).
bool valid_output_name(const std::string& n, bool dots) {
  return !n.empty() && n.size() <= 64 && n[0] != '.' &&
         std::all_of(n.begin(), n.end(), [&](char c) {
           return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' ||
                  (dots && c == '.');
         });
}

void read_walls(Reader& root, Config& cfg, const std::string& file) {
  std::set<std::string> names;
  for (const toml::table* t : table_array(root, "wall")) {
    Reader r(*t, "wall", file, t);
    WallConfig w;
    w.line = r.line();
    case_keys::read_keys(case_keys::wall_table(), r, w, cfg);
    w.moving = w.motion != WallMotion::Constant || norm(w.velocity) > 0;
    const char* key = r.has("radius") ? "radius" : r.has("points") ? "points" : "points_file";
    if (w.radius > 0) {
      w.points = geometry::circle_polyline(w.centre, w.radius, w.spacing);
      w.closed = true;
    }
    for (std::size_t k = 0; k + 1 < w.points.size(); ++k)
      if (norm(w.points[k + 1] - w.points[k]) <= 0)
        r.fail(r.node(key), key, "two consecutive points coincide");
    for (const auto& p : w.points)
      if (!cfg.domain.contains(p))
        r.fail(r.node(key), key, "a wall point lies outside the [domain] box");
    // Extrapolated walls stand in for the fluid's missing neighbours: their layers must fill the
    // support of a fluid particle dx/2 from the wall line, else the wall pushes too little and
    // the fluid leaks through it.
    const double spacing = w.spacing;                   // (dx unless given)
    const double reach = cfg.support() - 0.5 * cfg.dx;  // behind the wall line
    if (cfg.boundary == BoundaryMethod::Extrapolated && w.layers * spacing < reach * (1 - 1e-9)) {
      std::ostringstream os;
      os << "wall " << cfg.walls.size() << (w.name.empty() ? "" : " (\"" + w.name + "\")")
         << " has " << w.layers << " layer(s) of spacing " << spacing << " m, "
         << w.layers * spacing
         << " m deep, where the kernel's support reaches 2h - dx/2 = " << reach
         << " m behind the wall line (extrapolated walls): expected layers >= "
         << static_cast<int>(std::ceil(reach / spacing - 1e-9));
      r.fail(r.node("layers"), "layers", os.str());
    }
    if (r.node("name")) {
      if (!valid_output_name(w.name, false))
        r.fail(r.node("name"), "name", "expected 1-64 letters, digits, '_' or '-'");
      if (!names.insert(w.name).second)
        r.fail(r.node("name"), "name", "wall \"" + w.name + "\" is named twice");
    }
    cfg.walls.push_back(w);
  }
}

void read_gauges(Reader& root, Config& cfg, const std::string& file) {
  std::set<std::string> names;
  for (const toml::table* t : table_array(root, "gauge")) {
    Reader r(*t, "gauge", file, t);
    GaugeConfig g;
    case_keys::read_keys(case_keys::gauge_table(), r, g, cfg);
    if (!valid_output_name(g.name, true))
      r.fail(r.node("name"), "name",
             "expected 1-64 letters, digits, '_', '-' or '.', not starting with '.'");
    if (!names.insert(g.name).second)
      r.fail(r.node("name"), "name", "gauge \"" + g.name + "\" is defined twice");
    if (g.kind == GaugeKind::Point && !cfg.domain.contains(g.at))
      r.fail(r.node("at"), "at", "the point lies outside the [domain] box");
    if (g.kind == GaugeKind::Line && !(g.x >= cfg.domain.min[0] && g.x <= cfg.domain.max[0]))
      r.fail(r.node("x"), "x", "the line lies outside the [domain] box");
    if (g.interval == 0) g.interval = cfg.series_interval;
    cfg.gauges.push_back(g);
  }
}

// Checks of the whole case.
void check_case(const Config& cfg, const std::string& file) {
  if (cfg.periodic_x && (cfg.domain.max[0] - cfg.domain.min[0]) < 3 * cfg.support())
    throw CaseError(
        file +
        ": key 'domain.periodic_x': the domain must be at least 3 kernel supports (6h) wide");
  const std::size_t n = estimate_particles(cfg);
  if (n > cfg.max_particles)
    throw CaseError(
        file + ": key 'numerics.dx': the case would create about " + std::to_string(n) +
        " particles, more than run.max_particles = " + std::to_string(cfg.max_particles) +
        " (about " + std::to_string(n / 1'000'000 * 500) + " MB); raise dx or max_particles");
}

Config build_config(const toml::table& top, const std::string& file) {
  using namespace case_keys;
  Config cfg;
  cfg.source_file = file;
  Reader root(top, "", file, nullptr);
  read_table(root, top, run_table(), cfg, cfg, file);
  read_table(root, top, domain_table(), cfg, cfg, file, [&](Reader& r) { check_domain(r, cfg); });
  read_table(root, top, physics_table(), cfg, cfg, file);
  bool pressure_given = false;
  const toml::node* gradient_node = nullptr;
  read_table(root, top, numerics_table(), cfg, cfg, file, [&](Reader& r) {
    pressure_given = r.has("pressure_gradient");
    gradient_node = r.has("velocity_gradient") ? r.node("velocity_gradient") : nullptr;
    check_numerics(r, cfg);
  });
  read_table(root, top, implicit_table(), cfg.implicit, cfg, file);
  read_table(root, top, boundary_table(), cfg, cfg, file);
  read_table(root, top, checks_table(), cfg, cfg, file);
  read_table(root, top, analysis_table(), cfg, cfg, file);
  read_phases(root, cfg, file);
  check_body_force_phases(top, cfg, file);
  if (!pressure_given) resolve_pressure_gradient(cfg);
  check_lagged_gradient(cfg, gradient_node, file);
  read_beds(root, cfg, file);
  read_blocks(root, cfg, file);
  read_walls(root, cfg, file);
  read_gauges(root, cfg, file);
  root.finish();
  check_case(cfg, file);
  return cfg;
}

}  // namespace

std::vector<BlockConfig> Config::regions() const {
  std::vector<BlockConfig> out;
  for (const BedConfig& d : beds) {
    // the region below the profile down to `bottom`, or above it up to `level`
    auto add = [&](bool below, const std::string& phase, int index, double limit) {
      BlockConfig b;
      b.shape = below ? Shape::BelowProfile : Shape::AboveProfile;
      b.phase = phase;
      b.phase_index = index;
      b.points = d.profile;
      b.limit = limit;
      b.velocity = d.velocity;
      b.line = d.line;
      const Box box = geometry::ProfileRegion{d.profile, below, limit}.bounds();
      b.min = box.min;
      b.max = box.max;
      out.push_back(b);
    };
    add(true, d.phase, d.phase_index, d.bottom);
    if (!d.above_phase.empty()) add(false, d.above_phase, d.above_index, d.level);
  }
  out.insert(out.end(), blocks.begin(), blocks.end());
  return out;
}

std::size_t estimate_particles(const Config& cfg) {
  double n = 0;
  for (const auto& b : cfg.regions()) {
    if (b.hole) continue;
    double cells = 1;  // (a shape's bounding box: an upper bound)
    for (int k = 0; k < kDim; ++k)
      cells *= b.lattice == Lattice::Staggered
                   ? (b.max[k] - b.min[k]) / (std::sqrt(2.0) * cfg.dx) * (k == 0 ? 1 : 2) + 1
                   : std::floor((b.max[k] - b.min[k]) / cfg.dx + 1e-9);
    n += cells;
  }
  for (const auto& w : cfg.walls)
    n += (polyline_length(w.points, w.closed) / w.spacing + 2) * w.layers;
  return n > 4e18 ? static_cast<std::size_t>(4e18) : static_cast<std::size_t>(n);
}

Config parse_case(const std::string& text, const std::string& source_name,
                  const std::vector<std::string>& overrides) {
  toml::table top;
  try {
    top = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw CaseError(source_name + ":" + std::to_string(e.source().begin.line) +
                    ": TOML syntax error: " + std::string(e.description()));
  }
  for (const auto& o : overrides) apply_override(top, o);
  return build_config(top, source_name);
}

Config load_case(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CaseError(path + ": cannot open the case file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_case(ss.str(), path, overrides);
}

}  // namespace sedsph
