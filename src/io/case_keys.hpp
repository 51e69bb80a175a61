// Every case key declared once: its name, type, unit, default, range and doc line, bound to the
// Config member it fills. The reader (io/case_file.cpp), the resolved config.toml writer
// (io/case_writer.cpp) and the tables of docs/CASEFILE.md (`sedsph keys`) all come from these.
#pragma once
#include <toml++/toml.h>

#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "io/case_reader.hpp"
#include "io/config.hpp"

namespace sedsph::case_keys {

using case_reading::Reader;

// The names a choice key accepts, each with its enum value (one list per enum, used both ways).
template <class E>
using Names = std::vector<std::pair<std::string, E>>;

template <class E>
const std::string& name_of(const Names<E>& names, E e) {
  for (const auto& [s, v] : names)
    if (v == e) return s;
  return names.front().first;
}

// One key of a table whose values land in a struct S (Config, PhaseConfig, BlockConfig, ...).
template <class S>
struct Key {
  std::string name;
  std::string type, unit, default_doc, range_doc, doc;
  std::function<void(S&, Reader&, const Config&)> read;
  std::function<void(const S&, toml::table&)> write;
  // Only some values of earlier keys admit this key (e.g. the HBP keys need rheology = "hbp").
  std::function<bool(const S&)> applies;
  std::string applies_doc;
};

// A key that no longer exists: reading it is an error naming what replaced it.
struct Retired {
  std::string name, message;
};

template <class S>
struct Table {
  std::string name;    // "run", or "phase" for [[phase]]
  bool array = false;  // an array of tables [[name]]
  bool required = false;
  std::string title;  // the heading's text after the table's name
  std::vector<Key<S>> keys;
  std::vector<Retired> retired;
};

// The declarations (io/case_keys.cpp).
const Table<Config>& run_table();
const Table<Config>& domain_table();
const Table<Config>& physics_table();
const Table<Config>& numerics_table();
const Table<ImplicitConfig>& implicit_table();
const Table<Config>& boundary_table();
const Table<Config>& checks_table();
const Table<Config>& analysis_table();
const Table<PhaseConfig>& phase_table();
const Table<BlockConfig>& fluid_table();
const Table<BedConfig>& bed_table();
const Table<WallConfig>& wall_table();
const Table<GaugeConfig>& gauge_table();

// The enums' names (shared by the reader, the writer and the docs).
const Names<KernelType>& kernel_names();
const Names<ContinuityForm>& continuity_names();
const Names<PressureForm>& pressure_names();
const Names<BoundaryMethod>& boundary_names();

// Reads the keys of one table into s: each key that applies, in declaration order (a derived
// default may read an earlier key), then the unknown-key check.
template <class S>
void read_keys(const Table<S>& t, Reader& r, S& s, const Config& cfg) {
  for (const auto& old : t.retired)
    if (r.has(old.name)) r.fail(r.node(old.name), old.name, old.message);
  for (const auto& k : t.keys) {
    if (k.applies && !k.applies(s)) {
      if (r.has(k.name)) r.fail(r.node(k.name), k.name, "applies only " + k.applies_doc);
      continue;
    }
    k.read(s, r, cfg);
  }
  r.finish();
}

template <class S>
toml::table write_keys(const Table<S>& t, const S& s) {
  toml::table out;
  for (const auto& k : t.keys)
    if (!k.applies || k.applies(s)) k.write(s, out);
  return out;
}

// docs/CASEFILE.md's key tables, in Markdown.
std::string markdown_tables();

}  // namespace sedsph::case_keys
