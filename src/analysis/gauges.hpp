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
// on a line the elevation of the fluid's surface and the top of each phase (surface_on_line),
// "dry" where there is none. The time with 17 digits, so that a restart finds its rows exactly.
std::string gauge_row(const Simulation& sim, const GaugeConfig& g);

// The highest z on the vertical line x at which the kernel sum sum_j V_j W_j of the fluid (of one
// phase, or all with phase = -1) reaches 1/2, the point gauge's "dry" rule (linear between
// samples dx/8 apart): on still water about dx/2 above the top row; NaN where there is none.
double surface_on_line(const Simulation& sim, double x, int phase);

// The point interpolation alone (the tests check it): false where dry.
struct PointValues {
  double pressure = 0, u = 0, w = 0, density = 0, kernel_sum = 0;
};
bool interpolate_point(const Simulation& sim, const Vec& at, PointValues& out,
                       double min_kernel_sum = 0.5);

}  // namespace sedsph
