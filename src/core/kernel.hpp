// Smoothing kernels (MODEL.md §2). Both have support 2h. grad_factor(r) = (dW/dr)/r so that
// grad_i W_ij = r_ij * grad_factor(|r_ij|). Both take r as double or as SIMD lanes
// (core/lanes.hpp).
#pragma once
#include <algorithm>
#include <numbers>
#include <string>

#include "core/lanes.hpp"

namespace sedsph {

enum class KernelType { CubicSpline, WendlandC2 };

// Cubic spline, Monaghan & Lattanzio (1985); 2D normalisation 10/(7 pi h^2).
struct CubicSplineKernel {
  double h, inv_h, alpha;
  explicit CubicSplineKernel(double h_)
      : h(h_),
        inv_h(1.0 / h_),
        alpha(kDim == 2 ? 10.0 / (7.0 * std::numbers::pi * h_ * h_)
                        : 1.0 / (std::numbers::pi * h_ * h_ * h_)) {}
  double support() const { return 2.0 * h; }
  // Branch-free (a neighbour's q is below 1 for a quarter of the pairs, unpredictably):
  // W = alpha (t^3/4 - u^3) with t = max(2 - q, 0), u = max(1 - q, 0), which is the two-piece
  // spline.
  template <class S>
  S W(S r) const {
    const S q = r * inv_h;
    const S t = vmax(2.0 - q, S(0.0)), u = vmax(1.0 - q, S(0.0));
    return alpha * (0.25 * t * t * t - u * u * u);
  }
  // (dW/dr)/r: alpha/h^2 (-3 + 9q/4) for q < 1, -3 alpha t^2/(4 h r) for 1 <= q < 2, 0 beyond.
  template <class S>
  S grad_factor(S r) const {
    const S q = r * inv_h;
    const S t = vmax(2.0 - q, S(0.0));
    const S inner = alpha * inv_h * inv_h * (-3.0 + 2.25 * q);
    const S outer = -0.75 * alpha * inv_h * t * t / vmax(r, S(1e-300));
    return vselect(q < 1.0, inner, outer);
  }
};

// Wendland C2 (Wendland 1995); 2D normalisation 7/(4 pi h^2), support 2h.
struct WendlandC2Kernel {
  double h, inv_h, alpha;
  explicit WendlandC2Kernel(double h_)
      : h(h_),
        inv_h(1.0 / h_),
        alpha(kDim == 2 ? 7.0 / (4.0 * std::numbers::pi * h_ * h_)
                        : 21.0 / (16.0 * std::numbers::pi * h_ * h_ * h_)) {}
  double support() const { return 2.0 * h; }
  // Branch-free (t = max(1 - q/2, 0) is zero beyond the support), so the pair loop vectorises it.
  template <class S>
  S W(S r) const {
    const S q = r * inv_h;
    const S t = vmax(1.0 - 0.5 * q, S(0.0)), t2 = t * t;
    return alpha * t2 * t2 * (2.0 * q + 1.0);
  }
  template <class S>
  S grad_factor(S r) const {
    const S q = r * inv_h;
    const S t = vmax(1.0 - 0.5 * q, S(0.0));
    return -5.0 * alpha * inv_h * inv_h * t * t * t;  // (dW/dr)/r = -5 alpha q t^3 /(h r)
  }
};

inline const char* to_string(KernelType k) {
  return k == KernelType::CubicSpline ? "cubic_spline" : "wendland_c2";
}

// Call f(kernel) with the concrete kernel type: the one place where the kernel option is resolved.
template <class F>
decltype(auto) with_kernel(KernelType type, double h, F&& f) {
  if (type == KernelType::WendlandC2) return f(WendlandC2Kernel(h));
  return f(CubicSplineKernel(h));
}

}  // namespace sedsph
