// The loads on the named walls (forces.csv): the force and the moment that the fluid exerts on
// each [[wall]] with a name, in all and per phase, from the force pass's reactions.
#pragma once
#include <string>
#include <vector>

#include "io/config.hpp"
#include "solver/simulation.hpp"

namespace sedsph {

struct WallLoad {
  Vec force;          // N per metre of width
  double moment = 0;  // N m per metre about the wall's moment_about, anticlockwise (x right, z up)
};

// [k][0]: the k-th named wall's load from all the fluid; [k][1 + phase]: from one phase. The
// boundary particles' reactions of the last evaluation, summed in particle order.
std::vector<std::vector<WallLoad>> wall_loads(const Simulation& sim);

// forces.csv: time, then per named wall NAME_fx, NAME_fz, NAME_moment, and with more than one
// phase the same per phase (NAME_fx_PHASE, ...). The time with 17 digits (a restart keeps exactly
// its rows).
std::string forces_header(const Config& cfg);
std::string forces_row(const Simulation& sim);

}  // namespace sedsph
