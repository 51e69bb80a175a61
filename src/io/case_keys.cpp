// The case keys of the plain tables: [run], [domain], [physics], [numerics], [implicit],
// [boundary], [checks], [analysis]. The arrays of tables are in io/case_keys_arrays.cpp.
#include "io/case_keys.hpp"

#include "io/case_key_makers.hpp"

namespace sedsph::case_keys {

using namespace make;

const Names<KernelType>& kernel_names() {
  static const Names<KernelType> n{{"cubic_spline", KernelType::CubicSpline},
                                   {"wendland_c2", KernelType::WendlandC2}};
  return n;
}
const Names<ContinuityForm>& continuity_names() {
  static const Names<ContinuityForm> n{{"grenier", ContinuityForm::Grenier},
                                       {"classic", ContinuityForm::Classic}};
  return n;
}
const Names<PressureForm>& pressure_names() {
  static const Names<PressureForm> n{{"grenier", PressureForm::Grenier},
                                     {"symmetric", PressureForm::Symmetric}};
  return n;
}
const Names<BoundaryMethod>& boundary_names() {
  static const Names<BoundaryMethod> n{{"repulsive", BoundaryMethod::Repulsive},
                                       {"dynamic", BoundaryMethod::Dynamic},
                                       {"extrapolated", BoundaryMethod::Extrapolated}};
  return n;
}

namespace {

const Table<Config> kRun = [] {
  auto t = plain<Config>("run", true, "");
  t.keys = {
      string<Config>("name", &Config::name, "case",
                     "run name; the default output directory is `runs/<name>`"),
      number<Config>("end_time", &Config::end_time, "s", std::nullopt, {0, 1e9, true},
                     "simulated time to reach"),
      number<Config>("output_interval", &Config::output_interval, "s", std::nullopt, {0, 1e9, true},
                     "time between VTU frames and profile CSVs"),
      number<Config>("series_interval", &Config::series_interval, "s", {}, {0, 1e9, true},
                     "time between rows of `series.csv`",
                     {"output_interval/10",
                      [](const Config& s, const Config&) { return s.output_interval / 10; }}),
      number<Config>("stop_kinetic_fraction", &Config::stop_kinetic_fraction, "–", 0.0, {0, 1},
                     "stop when the kinetic energy falls below this fraction of its peak (0: off)"),
      number<Config>("checkpoint_interval", &Config::checkpoint_interval, "s", {}, {0, 1e9, true},
                     "simulated time between restart checkpoints (`checkpoints/`, the last two "
                     "kept; one is also written at the end)",
                     {"10 × output_interval",
                      [](const Config& s, const Config&) { return 10 * s.output_interval; }}),
      integer<Config>("max_particles", &Config::max_particles, 20'000'000, 1, 2'000'000'000,
                      "refuse cases that would create more particles (estimated before "
                      "allocating)"),
  };
  return t;
}();

const Table<Config> kDomain = [] {
  auto t = plain<Config>("domain", true, "");
  auto corner = [](std::string name, Vec Box::*m, std::string doc) {
    Key<Config> k{name, "[x, z]", "m", "**required**", "", std::move(doc), {}, {}, {}, {}};
    k.read = [=](Config& c, Reader& r, const Config&) { c.domain.*m = r.vec(name, std::nullopt); };
    k.write = [=](const Config& c, toml::table& out) { out.insert(name, to_array(c.domain.*m)); };
    return k;
  };
  t.keys = {
      corner("min", &Box::min,
             "lower corner of the domain box; fluid particles that leave it are removed and "
             "counted"),
      corner("max", &Box::max, "upper corner (max > min in every direction)"),
      boolean<Config>("periodic_x", &Config::periodic_x, false,
                      "periodic along x (the box must be at least 6h wide)"),
  };
  return t;
}();

// physics.body_force_phases: a list of [[phase]] names (checked against them once they are read:
// io/case_file.cpp).
Key<Config> phase_names() {
  Key<Config> k{"body_force_phases",
                "[string, …]",
                "–",
                "every phase",
                "`[[phase]]` names",
                "the phases that body_force drives (e.g. [\"water\"]: a current over a sand bed "
                "that does not drag the sand by the force itself)",
                {},
                {},
                {},
                {}};
  k.read = [](Config& c, Reader& r, const Config&) {
    const toml::node* n = r.node("body_force_phases");
    if (!n) return;
    const toml::array* a = n->as_array();
    if (!a || a->empty())
      r.fail(n, "body_force_phases", "expected a non-empty array of phase names");
    for (const auto& e : *a) {
      if (!e.is_string()) r.fail(n, "body_force_phases", "expected phase names (strings)");
      c.body_force_phases.push_back(*e.value<std::string>());
    }
  };
  k.write = [](const Config& c, toml::table& out) {
    if (c.body_force_phases.empty()) return;
    toml::array a;
    for (const auto& s : c.body_force_phases) a.push_back(s);
    out.insert("body_force_phases", a);
  };
  return k;
}

const Table<Config> kPhysics = [] {
  auto t = plain<Config>("physics", false, "");
  t.keys = {
      vec<Config>("gravity", &Config::gravity, "m/s²", Vec{{0.0, -9.81}},
                  "gravitational acceleration"),
      vec<Config>("body_force", &Config::body_force, "m/s²", Vec{},
                  "extra acceleration on the fluid particles of `body_force_phases` (channel "
                  "flows, currents)"),
      phase_names(),
      optional_number<Config>(
          "target_velocity", &Config::target_velocity, "m/s", NAN, "none", {-1e6, 1e6},
          "the mean x velocity of the driven phases' fluid particles that a controller holds by "
          "adjusting body_force's x (its value in the case: the first guess): F = F0 + 2e/τ + "
          "∫e dt/τ², e = target − mean velocity, once a step"),
      only_if<Config>(
          number<Config>("controller_time", &Config::controller_time, "s", 0.1, {0, 1e6, true},
                         "τ of the controller (critically damped for a flow "
                         "without drag): shorter than the flow's own time"),
          [](const Config& c) { return std::isfinite(c.target_velocity); }, "with target_velocity"),
  };
  return t;
}();

}  // namespace

const Table<Config>& run_table() { return kRun; }
const Table<Config>& domain_table() { return kDomain; }
const Table<Config>& physics_table() { return kPhysics; }

}  // namespace sedsph::case_keys

namespace sedsph::case_keys {

namespace {

std::string cell(std::string s) {  // a Markdown table cell: '|' escaped
  std::string out;
  for (char ch : s) {
    if (ch == '|') out += '\\';
    out += ch;
  }
  return out;
}

template <class S>
void markdown(const Table<S>& t, std::string& out) {
  out += t.array ? "## [[" + t.name + "]]" : "## [" + t.name + "]";
  out +=
      t.title + "\n| key | type | unit | default | range | meaning |\n|---|---|---|---|---|---|\n";
  for (const auto& k : t.keys) {
    std::string doc = k.doc;
    if (!k.applies_doc.empty()) doc += " (" + k.applies_doc + ")";
    out += "| " + k.name + " | " + cell(k.type) + " | " + k.unit + " | " + cell(k.default_doc) +
           " | " + cell(k.range_doc) + " | " + cell(doc) + " |\n";
  }
  out += "\n";
}

}  // namespace

std::string markdown_tables() {
  std::string out;
  markdown(run_table(), out);
  markdown(domain_table(), out);
  markdown(physics_table(), out);
  markdown(numerics_table(), out);
  markdown(implicit_table(), out);
  markdown(boundary_table(), out);
  markdown(checks_table(), out);
  markdown(analysis_table(), out);
  markdown(phase_table(), out);
  markdown(fluid_table(), out);
  markdown(bed_table(), out);
  markdown(wall_table(), out);
  markdown(gauge_table(), out);
  out.pop_back();  // one newline at the end
  return out;
}

}  // namespace sedsph::case_keys
