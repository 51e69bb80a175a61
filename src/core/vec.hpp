// Small fixed-size vector: the spatial dimension is a compile-time parameter (kDim).
#pragma once
#include <array>
#include <cmath>

namespace sedsph {

inline constexpr int kDim = 2;  // 2D now (x horizontal, z vertical); 3D is a recompile.

template <int D>
struct VecT {
  std::array<double, D> c{};
  constexpr double& operator[](int k) { return c[k]; }
  constexpr double operator[](int k) const { return c[k]; }
  constexpr VecT& operator+=(const VecT& o) { for (int k = 0; k < D; ++k) c[k] += o.c[k]; return *this; }
  constexpr VecT& operator-=(const VecT& o) { for (int k = 0; k < D; ++k) c[k] -= o.c[k]; return *this; }
  constexpr VecT& operator*=(double s) { for (int k = 0; k < D; ++k) c[k] *= s; return *this; }
  friend constexpr VecT operator+(VecT a, const VecT& b) { return a += b; }
  friend constexpr VecT operator-(VecT a, const VecT& b) { return a -= b; }
  friend constexpr VecT operator*(VecT a, double s) { return a *= s; }
  friend constexpr VecT operator*(double s, VecT a) { return a *= s; }
  friend constexpr double dot(const VecT& a, const VecT& b) {
    double s = 0; for (int k = 0; k < D; ++k) s += a.c[k] * b.c[k]; return s;
  }
  friend constexpr double norm2(const VecT& a) { return dot(a, a); }
  friend double norm(const VecT& a) { return std::sqrt(norm2(a)); }
};

using Vec = VecT<kDim>;

// Symmetric DxD tensor stored as its upper triangle (2D: xx, xz, zz).
struct SymTensor {
  double xx = 0, xz = 0, zz = 0;
  // contraction T·v
  Vec dot(const Vec& v) const { return Vec{{xx * v[0] + xz * v[1], xz * v[0] + zz * v[1]}}; }
};

// Full velocity gradient G_ab = du_a/dx_b.
struct Tensor2 {
  double xx = 0, xz = 0, zx = 0, zz = 0;  // xz = du_x/dz, zx = du_z/dx
};

}  // namespace sedsph
