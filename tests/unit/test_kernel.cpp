// Kernel normalisation, compact support and gradient consistency (MODEL.md §2).
#include <gtest/gtest.h>

#include "core/kernel.hpp"

using namespace sedsph;

template <class K>
void check_kernel(const K& k) {
  const double h = k.h;
  // Normalisation: the integral of W over the plane is 1 (midpoint rule on a fine grid).
  const double d = h / 200.0;
  double sum = 0;
  for (double x = -2 * h + d / 2; x < 2 * h; x += d)
    for (double z = -2 * h + d / 2; z < 2 * h; z += d) sum += k.W(std::sqrt(x * x + z * z)) * d * d;
  EXPECT_NEAR(sum, 1.0, 1e-4);
  // Compact support: zero at and beyond 2h, positive inside.
  EXPECT_EQ(k.W(2.0 * h * (1 + 1e-12)), 0.0);
  EXPECT_EQ(k.W(2.5 * h), 0.0);
  EXPECT_EQ(k.grad_factor(2.0 * h * (1 + 1e-12)), 0.0);
  EXPECT_LT(k.W(2.0 * h), 1e-30 * k.alpha);  // continuous at the edge of the support
  EXPECT_GT(k.W(1.999 * h), 0.0);
  // grad_factor * r is dW/dr: compare with a central difference, and it is never positive.
  for (double q = 0.05; q < 2.0; q += 0.05) {
    const double r = q * h, e = 1e-6 * h;
    const double fd = (k.W(r + e) - k.W(r - e)) / (2 * e);
    EXPECT_NEAR(k.grad_factor(r) * r, fd, 1e-5 * std::fabs(k.alpha / h)) << "q = " << q;
    EXPECT_LE(k.grad_factor(r), 0.0);
  }
}

TEST(Kernel, CubicSplineNormalisedCompactAndConsistent) { check_kernel(CubicSplineKernel(0.013)); }
TEST(Kernel, WendlandC2NormalisedCompactAndConsistent) { check_kernel(WendlandC2Kernel(0.0141)); }

TEST(Kernel, CubicSplineValuesMatchMonaghanLattanzio) {
  const double h = 1.0;
  CubicSplineKernel k(h);
  const double a = 10.0 / (7.0 * M_PI);
  EXPECT_NEAR(k.W(0.0), a, 1e-14);
  EXPECT_NEAR(k.W(1.0), a * 0.25, 1e-14);  // both branches meet at q = 1
  EXPECT_NEAR(k.W(1.5), a * 0.25 * 0.125, 1e-14);
}
