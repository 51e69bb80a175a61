// Gauges (`[[gauge]]`): what a run measures at a point or on a vertical line, one CSV row each.
#pragma once
#include <string>

#include "io/config.hpp"
#include "solver/simulation.hpp"

namespace sedsph {

// The CSV header of a gauge: time first, then its quantities in SI units.
std::string gauge_header(const Config& cfg, const GaugeConfig& g);
// One row: at a point the Shepard interpolation sum_j q_j V_j W_j / sum_j V_j W_j over the fluid
// particles (any phase) of pressure, u, w and density, or "dry" in each column where the kernel
// sum sum_j V_j W_j is below the gauge's min_kernel_sum (1/2: fewer than half a kernel of fluid);
// on a line the top of all the fluid (the free surface) and of each phase in the profile bin (width
// dx) that holds x, "dry" where there is none. The time with 17 digits, so that a restart finds its
// rows exactly.
std::string gauge_row(const Simulation& sim, const GaugeConfig& g);

// The point interpolation alone (the tests check it): false where dry.
struct PointValues {
  double pressure = 0, u = 0, w = 0, density = 0, kernel_sum = 0;
};
bool interpolate_point(const Simulation& sim, const Vec& at, PointValues& out,
                       double min_kernel_sum = 0.5);

}  // namespace sedsph
