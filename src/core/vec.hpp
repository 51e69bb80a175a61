// Small fixed-size vector: the spatial dimension is a compile-time parameter (kDim).
#pragma once
#include <array>
#include <cmath>

namespace sedsph {

inline constexpr int kDim = 2;  // 2D now (x horizontal, z vertical); 3D is a recompile.

// S is the scalar: double, or a SIMD vector of doubles (core/lanes.hpp) for the pair loop's lanes.
template <int D, class S = double>
struct VecT {
  std::array<S, D> c{};
  constexpr S& operator[](int k) { return c[k]; }
  constexpr const S& operator[](int k) const { return c[k]; }
  constexpr VecT& operator+=(const VecT& o) {
    for (int k = 0; k < D; ++k) c[k] += o.c[k];
    return *this;
  }
  constexpr VecT& operator-=(const VecT& o) {
    for (int k = 0; k < D; ++k) c[k] -= o.c[k];
    return *this;
  }
  constexpr VecT& operator*=(const S& s) {
    for (int k = 0; k < D; ++k) c[k] *= s;
    return *this;
  }
  friend constexpr VecT operator+(VecT a, const VecT& b) { return a += b; }
  friend constexpr VecT operator-(VecT a, const VecT& b) { return a -= b; }
  friend constexpr VecT operator*(VecT a, const S& s) { return a *= s; }
  friend constexpr VecT operator*(const S& s, VecT a) { return a *= s; }
  friend constexpr S dot(const VecT& a, const VecT& b) {
    S s = 0;
    for (int k = 0; k < D; ++k) s += a.c[k] * b.c[k];
    return s;
  }
  friend constexpr S norm2(const VecT& a) { return dot(a, a); }
  friend S norm(const VecT& a) {
    using std::sqrt;
    return sqrt(norm2(a));
  }
};

using Vec = VecT<kDim>;

// v turned anticlockwise by the angle (radians) in the x-z plane
inline Vec rotated(const Vec& v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {{c * v[0] - s * v[1], s * v[0] + c * v[1]}};
}

// Symmetric DxD tensor stored as its upper triangle (2D: xx, xz, zz).
template <class S = double>
struct SymTensorT {
  S xx = 0, xz = 0, zz = 0;
  // contraction T·v
  VecT<kDim, S> dot(const VecT<kDim, S>& v) const {
    return {{xx * v[0] + xz * v[1], xz * v[0] + zz * v[1]}};
  }
};
using SymTensor = SymTensorT<>;

// Full velocity gradient G_ab = du_a/dx_b.
template <class S = double>
struct Tensor2T {
  S xx = 0, xz = 0, zx = 0, zz = 0;  // xz = du_x/dz, zx = du_z/dx
};
using Tensor2 = Tensor2T<>;

}  // namespace sedsph
