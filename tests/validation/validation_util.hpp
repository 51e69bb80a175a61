// Helpers for the validation CTests: load a shipped case at a coarse resolution and run it.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "io/case_file.hpp"
#include "solver/simulation.hpp"

namespace sedsph::validation {

Config load(const std::string& case_name, const std::vector<std::string>& overrides = {});
// Step until t_end; on_step is called after every step (for invariants checked throughout).
void run_until(Simulation& sim, double t_end,
               const std::function<void(const Simulation&)>& on_step = {});

}  // namespace sedsph::validation
