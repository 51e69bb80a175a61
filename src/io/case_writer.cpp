// The resolved case file (config.toml in a run directory): every key with the value the run
// used, written from the key declarations (io/case_keys.hpp), so that the file parses back to
// the same Config (tests/unit/test_case_file.cpp and tests/cli/test_cli.py check it).
#include <toml++/toml.h>

#include <sstream>

#include "io/case_file.hpp"
#include "io/case_keys.hpp"

namespace sedsph {

std::string to_toml(const Config& c) {
  using namespace case_keys;
  toml::table t;
  for (const auto* table : {&run_table(), &domain_table(), &physics_table(), &numerics_table(),
                            &boundary_table(), &checks_table(), &analysis_table()})
    t.insert(table->name, write_keys(*table, c));
  t.insert(implicit_table().name, write_keys(implicit_table(), c.implicit));
  auto array = [&](const auto& table, const auto& items) {
    toml::array a;
    for (const auto& item : items) a.push_back(write_keys(table, item));
    t.insert(table.name, a);
  };
  array(phase_table(), c.phases);
  array(fluid_table(), c.blocks);
  if (!c.beds.empty()) array(bed_table(), c.beds);
  array(wall_table(), c.walls);
  array(gauge_table(), c.gauges);
  std::ostringstream os;
  os << "# Resolved configuration written by sedsph " SEDSPH_VERSION " (every default applied)\n"
     << t << "\n";
  return os.str();
}

}  // namespace sedsph
