// Case files (TOML, toml++): parse, validate, resolve defaults. Every problem is a CaseError
// naming file, line, key and what was expected; nothing is written before parsing succeeds.
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

#include "io/config.hpp"

namespace sedsph {

struct CaseError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Parse a case file. overrides are "dotted.key=toml_value" strings (the --set option), applied
// before validation, so they are checked like any other key.
Config load_case(const std::string& path, const std::vector<std::string>& overrides = {});
Config parse_case(const std::string& text, const std::string& source_name,
                  const std::vector<std::string>& overrides = {});

// The resolved configuration as TOML (written next to the results).
std::string to_toml(const Config& cfg);

// Estimated particle count of a configuration (refuse absurd cases before allocating).
std::size_t estimate_particles(const Config& cfg);

}  // namespace sedsph
