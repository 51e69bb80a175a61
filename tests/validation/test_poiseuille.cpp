// Plane Poiseuille flow (cases/poiseuille.toml, Morris et al. 1997): the steady profile matches
// u(z) = F z (2L - z)/(2 nu) within 2 % of the peak (L-infinity), and the error falls when dx
// halves; with the implicit viscous update too.
#include <gtest/gtest.h>

#include <sstream>

#include "validation/validation_util.hpp"

using namespace sedsph;

namespace {
std::string num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}
double profile_error(double dx, const std::string& update = "explicit") {
  const std::string lo = "fluid.0.min=[0.0," + num(dx / 2) + "]";
  const std::string hi = "fluid.0.max=[0.0005," + num(1e-3 - dx / 2) + "]";
  Config cfg = validation::load("poiseuille.toml", {"numerics.dx=" + num(dx), lo, hi,
                                                    "numerics.viscous_update=\"" + update + "\""});
  Simulation sim(cfg);
  validation::run_until(sim, 1.0);  // ten viscous decay times 4L^2/(pi^2 nu)
  const double F = 2e-4, nu = 1e-6, peak = F * 0.5e-3 * 0.5e-3 / (2 * nu);
  const Particles& p = sim.particles();
  double err = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fluid(i)) continue;
    const double z = p.pos[i][1];
    err = std::max(err, std::fabs(p.vel[i][0] - F * z * (1e-3 - z) / (2 * nu)) / peak);
  }
  std::printf("poiseuille dx=%g (%s viscosity, %ld steps): L-inf error / peak = %.4f %%\n", dx,
              update.c_str(), sim.step_count(), 100 * err);
  return err;
}
}  // namespace

TEST(Poiseuille, SteadyProfileAndConvergence) {
  const double coarse = profile_error(1e-3 / 20);
  const double fine = profile_error(1e-3 / 40);
  EXPECT_LT(coarse, 0.02);
  EXPECT_LT(fine, 0.02);
  EXPECT_LT(fine, coarse);
}

// The implicit viscous update has the explicit scheme's steady state: the same 2 % criterion.
TEST(Poiseuille, ImplicitViscositySteadyProfile) {
  EXPECT_LT(profile_error(1e-3 / 20, "implicit"), 0.02);
}
