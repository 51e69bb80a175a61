// Rates of change: the two neighbour passes of one evaluation.
//  pass 1 (GradientPass): velocity gradient -> |gamma_dot|, HBP viscosity, yield stress, SPS
//          stress, sediment concentration C (MODEL.md §4-§6);
//  pass 2 (ForcePass): momentum (P-10) and continuity (P-9), boundary forces, time-step data.
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <type_traits>

#include "core/pair_loop.hpp"
#include "core/threads.hpp"
#include "physics/pair_terms.hpp"
#include "physics/rheology.hpp"
#include "solver/pair_physics.hpp"
#include "solver/simulation.hpp"

namespace sedsph {

namespace {

// The kernel sums of the sediment concentration C_i = sum_sed W_ij / sum_fluid W_ij over the fluid
// neighbours (P-21); C = 1 (sediment) or 0 (water) for a particle without any.
struct ConcSums {
  double wsum = 0, wsed = 0;
  // a fluid pair's terms for both sides, with the phases of i and j
  static void add_pair(double W, bool sediment_i, bool sediment_j, ConcSums& ai, ConcSums& aj) {
    ai.wsum += W;
    aj.wsum += W;
    if (sediment_j) ai.wsed += W;
    if (sediment_i) aj.wsed += W;
  }
  double value(bool sediment) const { return wsum > 0 ? wsed / wsum : (sediment ? 1.0 : 0.0); }
};

// Sums of the velocity gradient (MODEL.md §5): G_i = sum V_j (u_j - u_i) (x) grad_i W, the
// renormalisation moment M, the kernel sums of the concentration C (P-21) and the neighbour count.
// Shared by the gradient pass and by the force pass when it carries the lagged SPS stress.
// The moments (M, My) only in the pass of a case that reads them (Moments): without them the
// accumulator that each pair's second side writes to is half the size.
template <int>
struct NoMoment {};
template <bool Moments>
struct GradientSumsT {
  Tensor2 G;
  [[no_unique_address]] std::conditional_t<Moments, SymTensor, NoMoment<0>> M;
  [[no_unique_address]] std::conditional_t<Moments, SymTensor, NoMoment<1>> My;
  ConcSums conc;
  std::uint32_t count = 0;
};
template <class S>
inline constexpr bool kIsGradientSums = false;
template <bool M>
inline constexpr bool kIsGradientSums<GradientSumsT<M>> = true;
// whether a sums type carries the renormalisation moment M (the force pass's do, for the lagged
// SPS)
template <class S>
inline constexpr bool kHasMoment = true;
template <>
inline constexpr bool kHasMoment<GradientSumsT<false>> = false;
// The force pass's share for the lagged SPS stress (water only): the gradient and its moment,
// when the gradient is renormalised; without that, the three sums of its symmetric part are all
// that the SPS stress and the shear rate read (D.xz = G.xz + G.zx: one sum fewer, and no moment).
template <class S = double>
struct GradientOnlySumsT {
  Tensor2T<S> G;
  SymTensorT<S> M;
};
template <class S = double>
struct StrainSumsT {
  SymTensorT<S> D;
};

// The renormalisation L = M^-1 of a kernel moment M = -sum V_j r_ij (x) grad W (the identity where
// M is near singular: at free surfaces).
SymTensor renormalisation(const SymTensor& M) {
  const double det = M.xx * M.zz - M.xz * M.xz;
  if (!(std::fabs(det) > 0.1)) return {1.0, 0.0, 1.0};
  return {M.zz / det, -M.xz / det, M.xx / det};
}

struct VelocityGradient {
  const Particles& p;
  const std::vector<PhaseData>& phases;
  bool correct;     // renormalise with M = -sum V_j r_ij (x) grad W (exact for linear fields)
  bool wall_shear;  // no-slip wall particles enter the gradient
  double dx;
  bool yield_moment =
      false;  // numerics.yield_term = "stress_divergence": also My, over fluid and no-slip walls

  // A pair of fluid particles, both sides' sums from the pair's shared terms: for j the same
  // u_j - u_i and r_ij (both signs flip), with V_i. Counts and concentration sums only into
  // GradientSums (not into the force pass's sums for the lagged SPS stress).
  template <bool M>
  [[gnu::always_inline]] void fluid_pair(std::size_t i, const Neighbour& nb, GradientSumsT<M>& ai,
                                         GradientSumsT<M>& aj) const {
    fluid_pair(i, p.mass[i] / p.rho[i], p.vel[i], nb, ai, aj);
  }
  // ... with i's volume m_i/rho_i and velocity given (read once per particle by the caller)
  template <class Sums>
  [[gnu::always_inline]] void fluid_pair(std::size_t i, double Vi, const Vec& ui,
                                         const Neighbour& nb, Sums& ai, Sums& aj) const {
    const std::size_t j = nb.j;
    const Vec& rij = nb.rij;
    const double F = nb.F;
    const double Vj = p.mass[j] / p.rho[j];
    gradient_terms(Vi, Vj, p.vel[j] - ui, rij, F, ai, aj);
    if constexpr (kIsGradientSums<Sums>) {
      if constexpr (kHasMoment<Sums>)
        if (yield_moment) {
          add_moment(ai.My, rij, F * Vj);
          add_moment(aj.My, rij, F * Vi);
        }
      ++ai.count;
      ++aj.count;
      // the concentration C counts fluid neighbours only
      ConcSums::add_pair(nb.W, phases[p.phase[i]].sediment, phases[p.phase[j]].sediment, ai.conc,
                         aj.conc);
    }
  }
  // The gradient's and the moment's terms of a fluid pair for both sides (S = double, or the pair
  // loop's lanes): du = u_j - u_i.
  template <class S, class Sums>
  [[gnu::always_inline]] void gradient_terms(double Vi, const S& Vj, const VecT<kDim, S>& du,
                                             const VecT<kDim, S>& rij, const S& F, Sums& ai,
                                             Sums& aj) const {
    if constexpr (std::is_same_v<Sums, StrainSumsT<S>>) {
      const SymTensorT<S> d = strain_term(du, rij, F);
      add(ai.D, d, Vj);
      add(aj.D, d, Vi);
    } else {
      const Tensor2T<S> g = gradient_term(du, rij, F);
      add(ai.G, g, Vj);
      add(aj.G, g, Vi);
      if constexpr (kHasMoment<Sums>)
        if (correct) {
          add_moment(ai.M, rij, F * Vj);
          add_moment(aj.M, rij, F * Vi);
        }
    }
  }
  // Fluid i, boundary j: counted; with boundary.wall_shear, no-slip walls shear the fluid: they
  // enter with Morris's extrapolated velocity (and the volume of the viscous sum). Off by
  // default, as in SPHysics.
  template <class Sums>
  void wall_pair(std::size_t i, const Neighbour& nb, Sums& a) const {
    const std::size_t j = nb.j;
    if constexpr (kIsGradientSums<Sums>) {
      ++a.count;
      // the yield stress's mirror on no-slip walls makes them part of its divergence's moment
      if constexpr (kHasMoment<Sums>)
        if (yield_moment && p.no_slip[j]) add_moment(a.My, nb.rij, nb.F * p.mass[j] / p.rho[j]);
    }
    if (!(p.no_slip[j] && wall_shear)) return;
    const Vec& rij = nb.rij;
    const double F = nb.F;
    const double V = p.mass[j] / p.rho[j];
    const Vec du = no_slip_velocity(p, i, j, rij, dx) - p.vel[i];
    if constexpr (std::is_same_v<Sums, StrainSumsT<>>) {
      add(a.D, strain_term(du, rij, F), V);
    } else {
      add(a.G, gradient_term(du, rij, F), V);
      if constexpr (kHasMoment<Sums>)
        if (correct) add_moment(a.M, rij, F * V);
    }
  }
  // The gradient: G, or G M^-1 where the inverse exists (not near free surfaces).
  template <class Sums>
  Tensor2 gradient(const Sums& a) const {
    if constexpr (!kHasMoment<Sums>) {
      return a.G;  // (a pass without M is one without the correction)
    } else {
      if (!correct) return a.G;
      const SymTensor L = renormalisation(a.M);
      const Tensor2& G = a.G;
      return {G.xx * L.xx + G.xz * L.xz, G.xx * L.xz + G.xz * L.zz, G.zx * L.xx + G.zz * L.xz,
              G.zx * L.xz + G.zz * L.zz};
    }
  }
  // From the strain sums (no renormalisation): a tensor with the gradient's xx, zz and xz + zx
  // (in its xz), which is all that the SPS stress and the shear rate read.
  Tensor2 gradient(const StrainSumsT<>& a) const { return {a.D.xx, a.D.xz, 0.0, a.D.zz}; }

  // (u_j - u_i) (x) r_ij F; enters times V.
  template <class S>
  static Tensor2T<S> gradient_term(const VecT<kDim, S>& du, const VecT<kDim, S>& rij, const S& F) {
    return {du[0] * rij[0] * F, du[0] * rij[1] * F, du[1] * rij[0] * F, du[1] * rij[1] * F};
  }
  // its symmetric part: xx, zz and xz + zx
  template <class S>
  static SymTensorT<S> strain_term(const VecT<kDim, S>& du, const VecT<kDim, S>& rij, const S& F) {
    return {du[0] * rij[0] * F, (du[0] * rij[1] + du[1] * rij[0]) * F, du[1] * rij[1] * F};
  }
  template <class S>
  static void add(Tensor2T<S>& t, const Tensor2T<S>& d, const auto& s) {
    t.xx += d.xx * s;
    t.xz += d.xz * s;
    t.zx += d.zx * s;
    t.zz += d.zz * s;
  }
  template <class S>
  static void add(SymTensorT<S>& t, const SymTensorT<S>& d, const auto& s) {
    t.xx += d.xx * s;
    t.xz += d.xz * s;
    t.zz += d.zz * s;
  }
  // a kernel moment's term -r_ij (x) r_ij F V (symmetric), with FV = F V
  template <class S>
  static void add_moment(SymTensorT<S>& t, const VecT<kDim, S>& rij, const S& FV) {
    t.xx -= rij[0] * rij[0] * FV;
    t.xz -= rij[0] * rij[1] * FV;
    t.zz -= rij[1] * rij[1] * FV;
  }
};

VelocityGradient velocity_gradient(const Config& cfg, const Particles& p,
                                   const std::vector<PhaseData>& phases) {
  return {p, phases, cfg.gradient_correction,
          cfg.wall_shear && cfg.boundary != BoundaryMethod::Dynamic, cfg.dx};
}

template <bool Moments>  // the renormalisation or the yield stress's moment
                         // (numerics.gradient_correction, yield_term)
struct GradientPass {
  VelocityGradient vg;
  const SPSModel& sps;
  bool use_sps;
  Particles& out;
  std::uint32_t*
      neighbours;  // if set: the number of neighbours of each i (sizes the implicit solve's rows)
  double* eta_yield;  // numerics.yield_term = "stress_divergence": each i's yield part of eta (else
                      // null)
  SymTensor* yield_L;  // ... and the renormalisation of its divergence, My^-1 (else null)

  using Acc = GradientSumsT<Moments>;
  bool wants(std::size_t i) const { return vg.p.kind[i] == Kind::Fluid; }
  Acc begin(std::size_t) const { return {}; }
  // Each pair once (core/pair_loop.hpp): between fluid particles both sides' sums; with a
  // boundary particle the one-sided term for the fluid side.
  [[gnu::always_inline]] void pair_both(std::size_t i, const Neighbour& nb, Acc& ai,
                                        Acc& aj) const {
    const std::size_t j = nb.j;
    const bool fi = vg.p.kind[i] == Kind::Fluid, fj = vg.p.kind[j] == Kind::Fluid;
    if (fi && fj) return vg.fluid_pair(i, nb, ai, aj);
    if (fi) vg.wall_pair(i, nb, ai);
    if (fj) vg.wall_pair(j, seen_from_j(nb, static_cast<std::uint32_t>(i)), aj);
  }
  void end(std::size_t i, Acc& a) const {
    const Particles& p = vg.p;
    if (neighbours) neighbours[i] = a.count;
    const PhaseData& ph = vg.phases[p.phase[i]];
    const Tensor2 G = vg.gradient(a);
    out.conc[i] = a.conc.value(ph.sediment);
    const double shear = rheology::shear_rate(G);
    out.shear_rate[i] = shear;
    if (ph.sediment) {
      const double ty = yield_stress(ph, out, i);
      out.tau_y[i] = ty;
      const double eta = rheology::hbp_viscosity(shear, ty, ph.hbp);
      if (eta_yield) {
        // The yield part as the particle's stress tau = eta_y gdot_ab (P-13; over rho, as the
        // SPS stress, whose slot a sediment particle does not use); the laminar term keeps the
        // power-law part.
        const double eta_p = rheology::hbp_power_viscosity(shear, ph.hbp);
        const double eta_y = std::max(0.0, eta - eta_p);
        const double s = eta_y / p.rho[i];
        out.eta[i] = eta_p;
        eta_yield[i] = eta_y;
        if constexpr (Moments) yield_L[i] = renormalisation(a.My);
        out.sps[i] = {2.0 * G.xx * s, (G.xz + G.zx) * s, 2.0 * G.zz * s};
      } else {
        out.eta[i] = eta;
        out.sps[i] = {};
      }
    } else {  // (eta_yield is zeroed for every particle before the pass)
      out.tau_y[i] = 0;
      out.eta[i] = ph.nu * p.rho[i];
      out.sps[i] = use_sps ? sps.stress_over_rho(G) : SymTensor{};
    }
  }
};

// Pressure of the wall particles for the extrapolated boundary (Adami, Hu & Adams 2012):
// P_w = (sum_f P_f W_wf + (g + f_body) . sum_f rho_f r_wf W_wf) / sum_f W_wf, the fluid's pressure
// carried hydrostatically to the wall particle; clamped at zero so walls never pull on the fluid.
struct WallPressurePass {
  const Particles& p;
  Vec g;
  Particles& out;

  struct Acc {
    double w = 0, pw = 0;
    Vec rw;
  };
  bool wants(std::size_t i) const { return p.kind[i] == Kind::Boundary; }
  Acc begin(std::size_t) const { return {}; }
  void pair(std::size_t, const Neighbour& nb, Acc& a) const {
    const std::size_t j = nb.j;
    if (p.kind[j] != Kind::Fluid) return;
    const double W = nb.W;
    a.w += W;
    a.pw += out.press[j] * W;
    a.rw += nb.rij * (p.rho[j] * W);
  }
  void end(std::size_t i, Acc& a) const {
    out.press[i] = a.w > 0 ? std::max(0.0, (a.pw + dot(g, a.rw)) / a.w) : 0.0;
  }
};

// The phases of a case, resolved once per run: the force pass is compiled for each (one source),
// so that a single-phase case's pair function has no per-pair phase lookups, interface test or
// mixed-pair viscosity.
enum class PhaseMix { OneNewtonian, OneHBP, Many };

// Fused (numerics.sps_stress = "lagged", water only): the pass also sums the velocity gradient
// (its symmetric part, or with the renormalisation the gradient and its moment) and leaves in
// out.sps the SPS stress that the next evaluation uses, as DualSPHysics does; the gradient pass
// is then not needed.
// Extras (the implicit viscous update, shifting or pressure-extrapolated walls): the accumulator
// carries those options' sums; Xsph (XSPH or shifting): it carries the XSPH sum, and with Extras
// shifting's. Without either it is 24 bytes (40 with XSPH): the time-step data are not in it
// (Local). StrainConc (numerics.velocity_gradient = "lagged" with a sediment phase): the symmetric
// part and the concentration's sums, and the next evaluation's rheology from them.
enum class FusedSums { None, Strain, Gradient, StrainConc };
template <PhaseMix Mix, FusedSums Fused, bool Extras, bool Xsph>
struct ForcePass {
  static constexpr bool FusedSps = Fused != FusedSums::None;
  // W itself (not its gradient) enters only XSPH, shifting and the tensile correction
  static constexpr bool kNeedsKernelValue =
      Xsph || Fused == FusedSums::StrainConc;  // (a case with shifting has Xsph)
  const Particles& p;
  const std::vector<PhaseData>& phases;
  const Config& cfg;
  const RepulsiveWall& wall;
  const std::vector<TaitEOS>& eos;
  const PairInputs& in;
  Particles& out;
  std::vector<ForceTotals>& totals;  // one per thread
  double h, eta2, delta_h_c0;
  bool dynamic_bc, extrapolated_bc, implicit_viscosity;
  ViscousCSR* csr;  // implicit viscosity: the rows' neighbours and geometric weights (else null)
  const std::vector<SymTensor>& sps_in;  // the SPS stress / rho of the momentum equation
  const double* conc_in;  // the concentrations of Owen's viscosity (lagged with StrainConc)
  VelocityGradient vg;    // FusedSps: the gradient sums (a copy: its flags stay in registers)
  const SPSModel& sps_model;
  bool yield_divergence;  // sediment-sediment pairs carry the particles' yield stresses in sps_in
  const SymTensor* yield_L;  // ... through the renormalised kernel gradient, (L_i + L_j)/2 grad W
  double inv_w_dx;           // numerics.shifting: 1 / W(dx), for the tensile term (0: no shifting)
  double inv_w_dp = 0;       // numerics.tensile_correction: 1 / W(dp) (0: off)
  bool lanes_on = true;  // the pair loop's lanes where kLanes allows them (Simulation::set_lanes)
  // Copies of the constants that the fluid pair function reads: members by value, so that on the
  // pair loop's copy of the pass they stay in registers (core/pair_loop.hpp).
  bool continuity_grenier = cfg.continuity == ContinuityForm::Grenier;
  bool implicit_all =
      cfg.implicit_scope == ImplicitScope::All;  // else only pairs with a sediment particle
  bool pressure_grenier = cfg.pressure_gradient == PressureForm::Grenier;
  bool sps_on = cfg.sps;
  DensityDiffusion diffusion = cfg.diffusion;
  double alpha = cfg.artificial_alpha, xsph_eps = cfg.xsph, interface_k = cfg.interface_k;
  Vec gravity = cfg.gravity;
  PhaseData phase0 = phases[0];  // the phase of a one-phase case
  TaitEOS eos0 = eos[0];

  // What the pair function reads of particle i, once per particle.
  struct Side {
    std::size_t i;
    bool fluid;
    std::uint8_t phase;
    double mass, rho, inv_rho, p_rho2, sound, press;
    Vec vel;
    double volume;   // m_i / rho_i (the fused SPS gradient)
    double tensile;  // R_i of the tensile correction (0 without it)
  };
  Side context(std::size_t i) const {
    return {i,
            p.kind[i] == Kind::Fluid,
            p.phase[i],
            p.mass[i],
            p.rho[i],
            in.inv_rho[i],
            in.p_rho2[i],
            in.sound[i],
            out.press[i],
            p.vel[i],
            FusedSps ? p.mass[i] / p.rho[i] : 0.0,
            inv_w_dp > 0 ? in.tensile[i] : 0.0};
  }
  ForceTotals* thread_totals = nullptr;  // this tile's thread's slot (bind_thread)
  void bind_thread(int t) { thread_totals = &totals[static_cast<std::size_t>(t)]; }

  // Lind et al. (2012) particle shifting: grad C_i = sum_j V_j (1 + 0.2 (W_ij/W(dx))^4) grad_i
  // W_ij; the tensile term (Monaghan 2000) also pushes apart particles that clump on a lattice. A
  // wall particle's volume: its wall's spacing to the dimension (the pressure-extrapolated walls
  // and the shifting's concentration count walls as filled space).
  double wall_volume(std::size_t j) const {
    return kDim == 2 ? p.spacing[j] * p.spacing[j] : std::pow(p.spacing[j], kDim);
  }
  Vec mean_renormalised(std::size_t i, std::size_t j, const Vec& rij) const {
    const SymTensor& a = yield_L[i];
    const SymTensor& b = yield_L[j];
    return SymTensor{0.5 * (a.xx + b.xx), 0.5 * (a.xz + b.xz), 0.5 * (a.zz + b.zz)}.dot(rij);
  }
  double shift_weight(double W) const {
    const double q = W * inv_w_dx, q2 = q * q;
    return 1.0 + 0.2 * q2 * q2;
  }

  struct NoExtras {};
  struct NoGradient {};
  struct NoXsph {};
  struct NoConc {};
  struct ExtraSums {
    double drho_wall = 0;  // pressure-extrapolated walls: continuity with the wall
    std::size_t k = 0;     // implicit viscosity: the next free entry of the particle's CSR row
  };
  struct NoShift {};
  struct ShiftSums {  // numerics.shifting (a case with it has Extras and Xsph)
    Vec gradc;        // the gradient of the particle concentration, with the tensile term
    double divr = 0;  // div r = -sum_j V_j r_ij . grad W (kDim inside the fluid)
  };
  // What the neighbours add to a particle: the array that the pair loop keeps per particle
  // (S = double), or kLanes particles' terms in the pair loop's lanes (S = Lanes).
  template <class S>
  struct AccT {
    VecT<kDim, S> a;
    S drho = 0;
    [[no_unique_address]] std::conditional_t<Xsph, VecT<kDim, S>, NoXsph> xsph;
    [[no_unique_address]] std::conditional_t<Extras, ExtraSums, NoExtras> x;
    [[no_unique_address]] std::conditional_t<Extras && Xsph, ShiftSums, NoShift> shift;
    [[no_unique_address]] std::conditional_t<
        Fused == FusedSums::Gradient, GradientOnlySumsT<S>,
        std::conditional_t<FusedSps, StrainSumsT<S>, NoGradient>>
        grad;
    [[no_unique_address]] std::conditional_t<Fused == FusedSums::StrainConc, ConcSums, NoConc> conc;
  };
  using Acc = AccT<double>;
  // A particle's time-step data (its pair count, largest sigma and nu) from its own sweep (in
  // registers: core/pair_loop.hpp); what a pair adds to them from j's side goes straight to the
  // thread's maxima (fold), which gives the same maxima as a per-particle sum would.
  template <class S>
  struct LocalT {
    S sigma = 0;
    double nu = 0;
    std::uint32_t pairs = 0;
  };
  using Local = LocalT<double>;

  // What the fluid pair function reads of neighbour j, each where a term needs it: from its index
  // (a pair of the list), or from kLanes consecutive particles (the pair loop's lanes; lanes
  // beyond the range read 0, and a density of 1 so that no term divides by 0).
  struct JAt {
    const ForcePass& f;
    std::size_t j;
    double mass() const { return f.p.mass[j]; }
    double rho() const { return f.p.rho[j]; }
    double inv_rho() const { return f.in.inv_rho[j]; }
    double p_rho2() const { return f.in.p_rho2[j]; }
    double press() const { return f.out.press[j]; }
    double sound() const { return f.in.sound[j]; }
    const Vec& vel() const { return f.p.vel[j]; }
    const SymTensor& sps() const { return f.sps_in[j]; }
    double tensile() const { return f.in.tensile[j]; }
  };
  // The arrays that the lanes read, as plain pointers: the loop keeps them in a local of its own
  // (lane_view, once per tile), which its vector stores cannot alias (a member would be
  // reloaded after each of them).
  struct LaneView {
    const double *mass, *rho, *inv_rho, *p_rho2, *press, *sound;
    const Vec* vel;
    const double *sps_xx, *sps_xz, *sps_zz;  // (in.sps_*: sps_in by component)
    const std::uint8_t* kind;
    const double* tensile;  // (in.tensile: empty without the tensile correction)
  };
  LaneView lane_view() const {
    return {p.mass.data(),
            p.rho.data(),
            in.inv_rho.data(),
            in.p_rho2.data(),
            out.press.data(),
            in.sound.data(),
            p.vel.data(),
            in.sps_xx.data(),
            in.sps_xz.data(),
            in.sps_zz.data(),
            reinterpret_cast<const std::uint8_t*>(p.kind.data()),
            in.tensile.data()};
  }
  struct JLanes {
    const LaneView& v;
    std::size_t k;
    int count;
    Lanes mass() const { return load_lanes(v.mass, k, count); }
    Lanes rho() const { return load_lanes(v.rho, k, count, 1.0); }
    Lanes inv_rho() const { return load_lanes(v.inv_rho, k, count); }
    Lanes p_rho2() const { return load_lanes(v.p_rho2, k, count); }
    Lanes press() const { return load_lanes(v.press, k, count); }
    Lanes sound() const { return load_lanes(v.sound, k, count); }
    VecT<kDim, Lanes> vel() const { return load_vec_lanes(v.vel, k, count); }
    SymTensorT<Lanes> sps() const {
      return {load_lanes(v.sps_xx, k, count), load_lanes(v.sps_xz, k, count),
              load_lanes(v.sps_zz, k, count)};
    }
    Lanes tensile() const { return load_lanes(v.tensile, k, count); }
  };

  // The pair loop's lanes (core/pair_loop.hpp): a one-phase Newtonian pass without the extras,
  // for its fluid particles; their pairs with walls are left to pair_both.
  static constexpr bool kLanes = Mix == PhaseMix::OneNewtonian && !Extras;
  static_assert(!(kLanes && Fused == FusedSums::StrainConc));
  using LaneLocal = LocalT<Lanes>;
  bool lanes() const { return lanes_on; }
  bool lanes_for(std::size_t i) const { return p.kind[i] == Kind::Fluid; }
  template <class A, class Fn>
  static void for_each_field(A& acc, Fn&& f) {
    static_assert(!Extras);
    for (int d = 0; d < kDim; ++d) f(acc.a[d]);
    f(acc.drho);
    if constexpr (Xsph)
      for (int d = 0; d < kDim; ++d) f(acc.xsph[d]);
    if constexpr (Fused == FusedSums::Gradient) {
      f(acc.grad.G.xx);
      f(acc.grad.G.xz);
      f(acc.grad.G.zx);
      f(acc.grad.G.zz);
      f(acc.grad.M.xx);
      f(acc.grad.M.xz);
      f(acc.grad.M.zz);
    } else if constexpr (FusedSps) {
      f(acc.grad.D.xx);
      f(acc.grad.D.xz);
      f(acc.grad.D.zz);
    }
  }
  [[gnu::always_inline]] LaneMask pair_lanes(const LaneView& view, const Side& si,
                                             LaneNeighbour& nb, AccT<Lanes>& ai, LaneLocal& li,
                                             AccT<Lanes>& aj) const {
    const LaneMask fluid =
        lanes_equal(view.kind, nb.k, nb.count, static_cast<std::uint8_t>(Kind::Fluid));
    LaneMask left = nb.in && !fluid;  // the walls, and Fourtakas's pairs beyond the series
    if (diffusion == DensityDiffusion::Fourtakas)
      left = left || (nb.in && !eos0.series_range(eos0.rho0 * dot(splat<Lanes>(gravity), nb.rij)));
    if (stdx::any_of(left)) {
      nb.in = nb.in && !left;
      nb.F = nb.keep(nb.F);
      nb.W = nb.keep(nb.W);
    }
    li.pairs += 2 * static_cast<std::uint32_t>(stdx::popcount(nb.in));
    fluid_terms(si, JLanes{view, nb.k, nb.count}, nb, ai, li, aj);
    return left;
  }
  void merge(Local& l, const LaneLocal& ll) const {
    l.sigma = std::max(l.sigma, hmax(ll.sigma));
    l.nu = std::max(l.nu, ll.nu);
    l.pairs += ll.pairs;
  }
  void fold(std::size_t k, const Local& l, ForceTotals& t) const {
    t.pairs += l.pairs;
    if (p.kind[k] != Kind::Fluid) return;
    t.sigma = std::max(t.sigma, l.sigma);
    t.note_courant(in.sound[k] + h * l.sigma, k);
    t.note_viscous(l.nu, k);
  }
  void finish(const Side& si, const Local& l) const { fold(si.i, l, *thread_totals); }
  bool wants(std::size_t i) const { return p.kind[i] == Kind::Fluid || dynamic_bc; }
  Acc begin(std::size_t i) const {
    Acc a;
    if constexpr (Extras)
      if (csr) a.x.k = csr->offset[i];
    return a;
  }
  // A wall's laminar weight for the implicit solve, -m_i (m_j 4
  // r.gradW/((rho_i+rho_j)(r^2+eta^2))), with (1 + beta) of Morris's extrapolation folded in; with
  // csr->with_nu also times the fluid particle's own nu, the wall pair's viscosity in the solve.
  // (Fluid pairs: fluid_terms.)
  void store_viscous(std::size_t i, std::size_t j, double r2, double F, double inv_r2e,
                     double factor, Acc& a) const {
    const double nu = csr->with_nu ? out.eta[i] / p.rho[i] : 1.0;
    store_weight(
        j,
        -p.mass[i] * factor * nu *
            pair::laminar_factor(p.mass[j], 1.0, 1.0 / (p.rho[i] + p.rho[j]), r2, F, inv_r2e),
        a);
  }
  void store_weight(std::size_t j, double geo, Acc& a) const {
    if constexpr (Extras) {
      csr->col[a.x.k] = static_cast<std::uint32_t>(j);
      csr->geo[a.x.k] = geo;
      ++a.x.k;
    }
  }

  // drho_i/dt's term of neighbour j, from i's density and j's mass and 1/rho
  template <class S>
  S continuity(auto rho_i, auto m_j, auto inv_rho_j, S ur, S F) const {
    return continuity_grenier ? S(pair::continuity_grenier(rho_i, m_j, inv_rho_j, ur, F))
                              : S(pair::continuity_classic(m_j, ur, F));
  }
  double continuity(std::size_t i, std::size_t j, double ur, double F) const {
    return continuity(p.rho[i], p.mass[j], in.inv_rho[j], ur, F);
  }
  // Whether the implicit update takes a pair's laminar term (else it is in the forces here).
  bool implicit_pair(const PhaseData& a, const PhaseData& b) const {
    return implicit_viscosity && (implicit_all || a.sediment || b.sediment);
  }

  // Each pair once (core/pair_loop.hpp): between fluid particles both sides' terms from the
  // pair's shared factors (each term is m_j X_ij for i and m_i X_ji for j); with a boundary
  // particle the one-sided terms of the sides that take part.
  [[gnu::always_inline]] void pair_both(const Side& si, const Neighbour& nb, Acc& ai, Local& li,
                                        Acc& aj) const {
    const std::size_t i = si.i, j = nb.j;
    if (si.fluid && p.kind[j] == Kind::Fluid) return fluid_pair(si, nb, ai, li, aj);
    if (wants(i)) one_sided(i, nb, ai, li);
    if (wants(j)) {
      Local lj;
      one_sided(j, seen_from_j(nb, static_cast<std::uint32_t>(i)), aj, lj);
      fold(j, lj, *thread_totals);
    }
  }

  [[gnu::always_inline]] void fluid_pair(const Side& si, const Neighbour& nb, Acc& ai, Local& li,
                                         Acc& aj) const {
    // The time-step data (pair count, the largest sigma and nu) go to i only: every pair is seen
    // by its i, so the pass's maxima are the same, and j's accumulator is not touched for them.
    li.pairs += 2;
    fluid_terms(si, JAt{*this, nb.j}, nb, ai, li, aj);
  }

  // A fluid pair's terms for both sides, written once for one pair (S = double) and for the pair
  // loop's lanes (S = Lanes: one-phase Newtonian passes without the extras, kLanes).
  template <class S, class J, class N>
  [[gnu::always_inline]] void fluid_terms(const Side& si, const J& jd, const N& nb, AccT<S>& ai,
                                          LocalT<S>& li, AccT<S>& aj) const {
    constexpr bool kOne = std::is_same_v<S, double>;
    constexpr bool kMany = Mix == PhaseMix::Many;
    static_assert(kOne || kLanes);
    const std::size_t i = si.i;
    const VecT<kDim, S>& rij = nb.rij;
    const S r2 = nb.r2, F = nb.F;
    const VecT<kDim, S> ui = splat<S>(si.vel), uj = jd.vel();  // (each of j's fields read once)
    const double mi = si.mass;
    const S mj = jd.mass();
    const S rhoj = jd.rho();
    const S inv_rho_j = jd.inv_rho();
    if constexpr (FusedSps)
      vg.gradient_terms(si.volume, S(mj * inv_rho_j), uj - ui, rij, F, ai.grad, aj.grad);
    const S inv_r2e = 1.0 / (r2 + eta2);
    const VecT<kDim, S> uij = ui - uj;
    const S ur = dot(uij, rij);  // = u_ji . r_ji
    const S sig = vabs(ur) * inv_r2e;
    li.sigma = vmax(li.sigma, nb.keep(sig));
    const PhaseData& pi = [&]() -> const PhaseData& {
      if constexpr (kMany)
        return phases[si.phase];
      else
        return phase0;
    }();
    const PhaseData& pj = [&]() -> const PhaseData& {
      if constexpr (kMany)
        return phases[p.phase[jd.j]];
      else
        return phase0;
    }();
    const double rhoi = si.rho;
    const double inv_rho_i = si.inv_rho;
    const S inv_rho_ij = inv_rho_i * inv_rho_j;
    const S inv_rho_sum = 1.0 / (rhoi + rhoj);  // (the laminar, artificial and XSPH terms)
    bool interface = false;
    if constexpr (kMany) interface = si.phase != p.phase[jd.j];
    // pressure (P-10) with the interface term (P-11) between different phases: the factor of
    // r_ij per unit neighbour mass, the same for both sides
    S R = 0.0;
    if constexpr (kMany)
      if (interface)
        R = pair::interface_term(interface_k, pi.rho0, pj.rho0, si.press, jd.press(), inv_rho_ij);
    if constexpr (Xsph)  // (the Xsph variant has W)
      if (inv_w_dp > 0) R += pair::tensile_term(si.tensile + jd.tensile(), nb.W * inv_w_dp);
    S fr = pressure_grenier
               ? pair::pressure_factor_grenier(1.0, si.press, jd.press(), inv_rho_ij, R, F)
               : pair::pressure_factor(1.0, si.p_rho2, jd.p_rho2(), R, F);
    // pair viscosity (MODEL.md §6); with the implicit update the laminar term of the pairs in its
    // scope is left to Simulation::implicit_viscosity
    double nu_ij;
    if constexpr (Mix == PhaseMix::OneNewtonian)
      nu_ij = pi.nu;  // = the mean of two equal values
    else if constexpr (Mix == PhaseMix::OneHBP)
      nu_ij = sediment_pair_viscosity(out, i, jd.j);
    else
      nu_ij = pair_viscosity(pi, pj, out, conc_in, i, jd.j);
    if (!implicit_pair(pi, pj)) {
      if (nu_ij > 0) {  // (an inviscid phase, nu = 0, skips the term)
        const S lam = pair::laminar_factor(1.0, nu_ij, inv_rho_sum, r2, F, inv_r2e);
        ai.a += uij * (mj * lam);
        aj.a -= uij * (mi * lam);  // u_ji = -u_ij
      }
    } else if constexpr (kOne) {  // (the same weight in both rows: the system is symmetric)
      const double geo = -(mi * mj) * pair::laminar_factor(1.0, csr->with_nu ? nu_ij : 1.0,
                                                           inv_rho_sum, r2, F, inv_r2e);
      store_weight(jd.j, geo, ai);
      store_weight(i, geo, aj);
    }
    li.nu = std::max(li.nu, nu_ij);
    if constexpr (Fused == FusedSums::StrainConc)
      ConcSums::add_pair(nb.W, pi.sediment, pj.sediment, ai.conc, aj.conc);
    if (alpha > 0) {
      const S cij = 0.5 * (si.sound + jd.sound());
      fr += pair::artificial_factor(1.0, alpha, h, cij, 2.0 * inv_rho_sum, ur, F, inv_r2e);
    }
    VecT<kDim, S> f = rij * fr;
    // the particles' stresses: SPS between water particles (P-8), the yield stress between
    // sediment particles (numerics.yield_term = "stress_divergence")
    const bool yield_pair = yield_divergence && pi.sediment && pj.sediment;
    if ((sps_on && !pi.sediment && !pj.sediment) || yield_pair) {
      const SymTensor& ti = sps_in[i];
      // (a reference: a copy of j's stress, spilled to the stack and reloaded as a pair across its
      // two stores, stalled store forwarding)
      const auto& tj = jd.sps();
      const double ri = inv_rho_i;
      const S rj = inv_rho_j;
      const SymTensorT<S> t{ti.xx * ri + tj.xx * rj, ti.xz * ri + tj.xz * rj,
                            ti.zz * ri + tj.zz * rj};
      // the yield stress through the pair's mean renormalisation: symmetric in i and j, so the
      // term stays antisymmetric (momentum exact), and a uniform stress has the exact flux
      if constexpr (kOne)
        f += t.dot(yield_pair ? mean_renormalised(i, jd.j, rij) : rij) * F;
      else
        f += t.dot(rij) * F;
    }
    ai.a += f * mj;
    aj.a -= f * mi;  // r_ji = -r_ij
    ai.drho += continuity(rhoi, mj, inv_rho_j, ur, F);
    aj.drho += continuity(rhoj, mi, inv_rho_i, ur, F);  // u_ji . r_ji = u_ij . r_ij
    if (diffusion != DensityDiffusion::None && !interface) {
      S dij = rhoi - rhoj, dji = rhoj - rhoi;
      if (diffusion == DensityDiffusion::Fourtakas) {  // not odd in r_ij: both sides
        const TaitEOS& e = kMany ? eos[si.phase] : eos0;
        const auto hydro = e.density_change_both(nb.keep(e.rho0 * dot(splat<S>(gravity), rij)));
        dij -= hydro.plus;
        dji -= hydro.minus;
      }
      ai.drho += pair::density_diffusion(delta_h_c0, mj * inv_rho_j, dij, r2, F, inv_r2e);
      aj.drho += pair::density_diffusion(delta_h_c0, mi * inv_rho_i, dji, r2, F, inv_r2e);
    }
    if constexpr (Extras && Xsph) {
      if (inv_w_dx > 0) {
        const Vec g = rij * (F * shift_weight(nb.W));
        ai.shift.gradc += g * (mj * inv_rho_j);
        aj.shift.gradc -= g * (mi * inv_rho_i);  // grad_j W_ji = -grad_i W_ij
        ai.shift.divr -= r2 * F * mj * inv_rho_j;
        aj.shift.divr -= r2 * F * mi * inv_rho_i;
      }
    }
    if constexpr (Xsph) {
      if (xsph_eps > 0) {
        const VecT<kDim, S> x = uij * (2.0 * inv_rho_sum * nb.W);
        ai.xsph -= x * mj;  // (u_j - u_i) m_j 2 W/(rho_i + rho_j)
        aj.xsph += x * mi;
      }
    }
  }

  // Fluid i with a boundary particle j, or a dynamic boundary particle i (continuity only).
  void one_sided(std::size_t i, const Neighbour& nb, Acc& a, Local& l) const {
    const std::size_t j = nb.j;
    const Vec& rij = nb.rij;
    const double r2 = nb.r2, F = nb.F;
    ++l.pairs;
    const bool fi = p.kind[i] == Kind::Fluid, fj = p.kind[j] == Kind::Fluid;
    if (!fi) {  // dynamic boundary particle: continuity from its fluid neighbours only
      if (fj) a.drho += continuity(i, j, dot(p.vel[i] - p.vel[j], rij), F);
      return;
    }
    if constexpr (FusedSps) vg.wall_pair(i, nb, a.grad);
    const double inv_r2e = 1.0 / (r2 + eta2);
    const Vec uij = p.vel[i] - p.vel[j];
    const double ur = dot(uij, rij);
    l.sigma = std::max(l.sigma, std::fabs(ur) * inv_r2e);
    // fluid i, boundary j
    if constexpr (Extras && Xsph) {
      if (inv_w_dx > 0) {  // walls count in the concentration: no shift into them
        const double Vj = wall_volume(j);
        a.shift.gradc += rij * (F * shift_weight(nb.W) * Vj);
        a.shift.divr -= r2 * F * Vj;
      }
    }
    const double nu_i = out.eta[i] * in.inv_rho[i];
    const PhaseData& ph_i = phases[p.phase[i]];
    const bool wall_implicit = implicit_pair(ph_i, ph_i);  // (the wall mirrors the fluid particle)
    Vec uj = p.vel[j];
    if constexpr (Extras) {
      if (extrapolated_bc) {
        // Wall particles carry the pressure extrapolated from the fluid (WallPressurePass) and the
        // fluid's own density (a mirror), so the pressure term of both forms reduces to
        // -V_j (P_i + P_j)/rho_i grad W: the near-wall fluid gets full kernel support.
        const double Vj = wall_volume(j);
        double fr = -Vj * (out.press[i] + out.press[j]) * in.inv_rho[i] * F;
        if (cfg.artificial_alpha > 0)
          fr += pair::artificial_factor(Vj * p.rho[i], cfg.artificial_alpha, h, in.sound[i],
                                        in.inv_rho[i], ur, F, inv_r2e);
        a.a += rij * fr;
        a.x.drho_wall += p.rho[i] * Vj * ur * F;  // continuity with the moving wall
      }
    }
    if (!dynamic_bc) {
      if (!extrapolated_bc &&
          p.layer[j] == 0) {  // repulsive force from the wall line (MODEL.md §8)
        const Vec& n = p.normal[j];
        const Vec t{{n[1], -n[0]}};
        const double psi = dot(rij, n), xi = dot(rij, t);
        const double uperp = dot(uij, n);
        a.a += n * (wall.sphysics2d
                        ? wall.magnitude(psi, xi, uperp, in.sound[i], p.pos[i][1], p.spacing[j],
                                         p.pos[j][1], dot(p.vel[j], p.vel[j]))
                        : wall.magnitude(psi, xi, uperp, in.sound[i], p.pos[i][1], p.spacing[j]));
        if (cfg.wall_viscosity > 0)  // SPHysics2D's wall viscosity, from the same wall particles
          a.a += uij * pair::wall_viscosity_factor(p.mass[i] * in.inv_rho[i], cfg.wall_viscosity,
                                                   r2, F, inv_r2e);
      }
      if (p.no_slip[j]) {
        const double beta = no_slip_ratio(p, j, rij, cfg.dx);
        uj = p.vel[j] + (p.vel[j] - p.vel[i]) * beta;
        if (wall_implicit) store_viscous(i, j, r2, F, inv_r2e, 1.0 + beta, a);
      }
    } else {  // dynamic boundary particle: pressure like a fluid particle
      if (wall_implicit && p.no_slip[j]) store_viscous(i, j, r2, F, inv_r2e, 1.0, a);
      const double rhoi = p.rho[i], rhoj = p.rho[j];
      double fr = pair::pressure_factor(p.mass[j], in.p_rho2[i], in.p_rho2[j], 0.0, F);
      if (cfg.artificial_alpha > 0) {
        const double cij = 0.5 * (in.sound[i] + in.sound[j]);
        fr += pair::artificial_factor(p.mass[j], cfg.artificial_alpha, h, cij, 2.0 / (rhoi + rhoj),
                                      ur, F, inv_r2e);
      }
      a.a += rij * fr;
      a.drho += continuity(i, j, ur, F);
    }
    if (p.no_slip[j]) {
      if (!wall_implicit)
        a.a += (p.vel[i] - uj) *
               pair::laminar_factor(p.mass[j], nu_i, 1.0 / (p.rho[i] + p.rho[j]), r2, F, inv_r2e);
      // a no-slip wall carries the fluid's own yield stress (a mirror, as it carries its density):
      // m_j (tau_i/rho_i^2 + tau_i/rho_i^2) . grad W
      if (yield_divergence && phases[p.phase[i]].sediment)
        a.a += sps_in[i].dot(yield_L[i].dot(rij)) * (2.0 * p.mass[j] * in.inv_rho[i] * F);
      l.nu = std::max(l.nu, nu_i);
    }
  }

  void end(std::size_t i, Acc& a) const {
    // Walls push and never pull (P_w >= 0): their continuity term may compress the fluid and
    // undo that compression, but not stretch it below its rest density (a splash leaving a wall
    // would otherwise be left in tension).
    out.drho[i] = a.drho;
    if constexpr (Extras) {
      const bool stretch =
          a.x.drho_wall < 0 && p.kind[i] == Kind::Fluid && p.rho[i] <= eos[p.phase[i]].rho0;
      if (!stretch) out.drho[i] += a.x.drho_wall;
      if (csr) csr->used[i] = static_cast<std::uint32_t>(a.x.k - csr->offset[i]);
    }
    if (p.kind[i] != Kind::Fluid) {
      out.acc[i] = Vec{};
      return;
    }
    if constexpr (FusedSps) {  // the next evaluation's shear rate and SPS stress (and C)
      const Tensor2 G = vg.gradient(a.grad);
      out.shear_rate[i] = rheology::shear_rate(G);
      if constexpr (Fused == FusedSums::StrainConc) {
        const bool sediment = phases[p.phase[i]].sediment;
        out.conc[i] = a.conc.value(sediment);
        out.sps[i] = sps_on && !sediment ? sps_model.stress_over_rho(G) : SymTensor{};
      } else {  // water only (the case file checks it)
        out.sps[i] = sps_model.stress_over_rho(G);
      }
    }
    if (phases[p.phase[i]].frozen) {
      out.acc[i] = Vec{};
      if (out.position_correction) out.xsph[i] = Vec{};
      return;
    }
    out.acc[i] = a.a + cfg.gravity + cfg.body_force;
    // the position update's correction: XSPH, and the shifting velocity -A h |u_i| grad C_i, so
    // that the step displaces the particle by -A h |u_i| dt grad C_i (Lind et al. 2012)
    // (a case with XSPH or shifting has Xsph: without it there is no position correction)
    if constexpr (Xsph) {
      if (!out.position_correction) return;
      out.xsph[i] = a.xsph * cfg.xsph;
      // (not at a free surface, where div r falls below kDim - 0.5, as Lee et al. 2008 detect it:
      // there the shift would push the particle out of the fluid)
      if constexpr (Extras)
        if (inv_w_dx > 0 && a.shift.divr > kDim - 0.5)
          out.xsph[i] -= a.shift.gradc * (cfg.shifting * h * norm(p.vel[i]));
    }
  }
};

}  // namespace

// Particles pass 1 skipped: Newtonian values (boundaries always, so that no stale value from
// before a re-sort is written out or read back after a restart). With the lagged rheology the
// fluid's viscosity and yield stress from the lagged shear rate and the current pressure (the
// force pass then writes the shear rate, C and the SPS stress that the next evaluation lags).
[[gnu::always_inline]] inline void Simulation::rheology_outside_pass1(std::size_t i) {
  Particles& p = p_;
  if (need_gradient_ && p.kind[i] == Kind::Fluid) return;
  if (lagged_rheology_ && p.kind[i] == Kind::Fluid) {
    const PhaseData& ph = phases_[p.phase[i]];
    p.tau_y[i] = ph.sediment ? yield_stress(ph, p, i) : 0.0;
    p.eta[i] = ph.sediment ? rheology::hbp_viscosity(p.shear_lagged[i], p.tau_y[i], ph.hbp)
                           : ph.nu * p.rho[i];
    return;
  }
  p.eta[i] = p.kind[i] == Kind::Fluid ? cfg_.phases[p.phase[i]].nu * p.rho[i] : 0.0;
  if (p.rheology_fields) {
    p.conc[i] = 0;
    p.shear_rate[i] = 0;
    p.tau_y[i] = 0;
    p.sps[i] = {};
  }
}

// Particle i's pressure from the EOS, and its per-particle inputs of the force pass.
[[gnu::always_inline]] inline void Simulation::pressure_and_inputs(std::size_t i) {
  Particles& p = p_;
  const bool active = p.kind[i] == Kind::Fluid || cfg_.boundary == BoundaryMethod::Dynamic;
  p.press[i] = active ? eos_[p.phase[i]].pressure(p.rho[i], p.background_pressure(i)) : 0.0;
  if (p.kind[i] == Kind::Boundary && cfg_.boundary == BoundaryMethod::Dynamic)
    p.press[i] = std::max(p.press[i], 0.0);  // DBC walls push, never pull
  const double inv_rho = 1.0 / p.rho[i];
  pair_in_.inv_rho[i] = inv_rho;
  pair_in_.p_rho2[i] = p.press[i] * inv_rho * inv_rho;
  pair_in_.sound[i] = eos_[p.phase[i]].sound_speed(p.rho[i]);
  if (cfg_.tensile_correction) pair_in_.tensile[i] = pair::tensile_coefficient(pair_in_.p_rho2[i]);
}

// Pass 1: shear rates, viscosities, yield stresses, SPS stresses and concentrations from the
// current velocities and pressures.
void Simulation::update_rheology(std::uint32_t* neighbours) {
  Particles& p = p_;
  const std::size_t n = p.size();
  if (need_gradient_) {
    with_kernel(cfg_.kernel, cfg_.h(), [&](const auto& kernel) {
      VelocityGradient vg = velocity_gradient(cfg_, p, phases_);
      vg.yield_moment = !eta_yield_.empty();
      auto run = [&](auto moments) {
        GradientPass<decltype(moments)::value> g{vg,
                                                 sps_,
                                                 cfg_.sps,
                                                 p,
                                                 neighbours,
                                                 eta_yield_.empty() ? nullptr : eta_yield_.data(),
                                                 yield_L_.empty() ? nullptr : yield_L_.data()};
        if (serial_)
          for_each_pair(SerialPolicy{}, neighbours_, p.pos, kernel, g);
        else
          for_each_pair(OpenMPPolicy{}, neighbours_, p.pos, kernel, g);
      };
      if (vg.correct || vg.yield_moment)
        run(std::true_type{});
      else
        run(std::false_type{});
    });
  }
  loop_.each(n, [&](std::size_t i) { rheology_outside_pass1(i); });
}

void Simulation::compute_rates(double /*t*/) {
  const auto t_start = std::chrono::steady_clock::now();
  Particles& p = p_;
  const std::size_t n = p.size();
  // pressure from the EOS, and the per-particle inputs of the force pass
  pair_in_.resize(n);
  if (cfg_.tensile_correction) pair_in_.tensile.resize(n);
  // (the lanes read the SPS stress by component)
  const bool sps_components = lanes_ && lanes_force_ && cfg_.sps;
  const std::vector<SymTensor>& sps_in = lagged_sps_ ? p.sps_lagged : p.sps;
  if (sps_components) {
    pair_in_.sps_xx.resize(n);
    pair_in_.sps_xz.resize(n);
    pair_in_.sps_zz.resize(n);
  }
  auto copy_sps = [&](std::size_t i) {
    pair_in_.sps_xx[i] = sps_in[i].xx;
    pair_in_.sps_xz[i] = sps_in[i].xz;
    pair_in_.sps_zz[i] = sps_in[i].zz;
  };
  if (!need_gradient_) {
    // Without pass 1 the per-particle inputs are one loop (one parallel region instead of three:
    // docs/DECISIONS.md, "fewer parallel regions").
    loop_.each(n, [&](std::size_t i) {
      pressure_and_inputs(i);
      rheology_outside_pass1(i);
      if (sps_components) copy_sps(i);
    });
  } else {
    loop_.each(n, [&](std::size_t i) { pressure_and_inputs(i); });
  }
  force_totals_.assign(static_cast<std::size_t>(std::max(1, omp_get_max_threads())), ForceTotals{});
  const bool implicit = cfg_.viscous_update == ViscousUpdate::Implicit;
  // the implicit rows sized by the gradient pass's neighbour counts (else at each list build)
  const bool count_here = implicit && need_gradient_;
  if (count_here) neighbour_count_.assign(n, 0);
  if (cfg_.yield_term == YieldTerm::StressDivergence) {
    eta_yield_.assign(n, 0.0);
    yield_L_.assign(n, SymTensor{1.0, 0.0, 1.0});
  }
  if (need_gradient_) {
    update_rheology(count_here ? neighbour_count_.data() : nullptr);
    if (sps_components) loop_.each(n, copy_sps);
  }
  const double h = cfg_.h(), eta2 = 0.01 * h * h;
  with_kernel(cfg_.kernel, h, [&](const auto& kernel) {
    if (implicit) {  // rows of the implicit viscous system
      if (count_here) size_rows();
      // Without Picard re-evaluations every solve uses this evaluation's viscosities: the rows
      // then carry nu_ij geo, and the assembly computes no pair viscosity.
      csr_.with_nu = cfg_.implicit_picard == 0;
    }
    const bool extrapolated = cfg_.boundary == BoundaryMethod::Extrapolated;
    if (extrapolated) {
      WallPressurePass w{p, cfg_.gravity + cfg_.body_force, p};
      if (serial_)
        for_each_pair(SerialPolicy{}, neighbours_, p.pos, kernel, w);
      else
        for_each_pair(OpenMPPolicy{}, neighbours_, p.pos, kernel, w);
    }
    const VelocityGradient vg = velocity_gradient(cfg_, p, phases_);
    const double* conc_in =
        p.rheology_fields ? (lagged_rheology_ ? p.conc_lagged : p.conc).data() : nullptr;
    auto force_pass_with = [&](auto mix, auto fused, auto extras, auto xsph) {
      ForcePass<decltype(mix)::value, decltype(fused)::value, decltype(extras)::value,
                decltype(xsph)::value>
          f{p,
            phases_,
            cfg_,
            wall_,
            eos_,
            pair_in_,
            p,
            force_totals_,
            h,
            eta2,
            cfg_.diffusion_delta * h * c0_,
            cfg_.boundary == BoundaryMethod::Dynamic,
            extrapolated,
            implicit,
            implicit ? &csr_ : nullptr,
            sps_in,
            conc_in,
            vg,
            sps_,
            !eta_yield_.empty(),
            yield_L_.data(),
            cfg_.shifting > 0 ? 1.0 / kernel.W(cfg_.dx) : 0.0};
      f.lanes_on = lanes_;
      if (cfg_.tensile_correction)
        f.inv_w_dp = 1.0 / kernel.W(pair::tensile_spacing(cfg_.kernel) * h);
      if (serial_)
        for_each_pair(SerialPolicy{}, neighbours_, p.pos, kernel, f);
      else
        for_each_pair(OpenMPPolicy{}, neighbours_, p.pos, kernel, f);
    };
    const bool extras = force_pass_extras();
    auto force_pass = [&](auto mix, auto fused) {
      // (shifting's sums and the tensile correction's W are in the XSPH variant)
      const bool xsph = cfg_.xsph > 0 || cfg_.shifting > 0 || cfg_.tensile_correction;
      if (extras && xsph)
        force_pass_with(mix, fused, std::true_type{}, std::true_type{});
      else if (extras)
        force_pass_with(mix, fused, std::true_type{}, std::false_type{});
      else if (xsph)
        force_pass_with(mix, fused, std::false_type{}, std::true_type{});
      else
        force_pass_with(mix, fused, std::false_type{}, std::false_type{});
    };
    using One = std::integral_constant<PhaseMix, PhaseMix::OneNewtonian>;
    using Many = std::integral_constant<PhaseMix, PhaseMix::Many>;
    using NotFused = std::integral_constant<FusedSums, FusedSums::None>;
    using StrainConc = std::integral_constant<FusedSums, FusedSums::StrainConc>;
    auto fused_or_not = [&](auto mix) {
      if (!fused_sps_)
        force_pass(mix, NotFused{});
      else if (cfg_.gradient_correction)
        force_pass(mix, std::integral_constant<FusedSums, FusedSums::Gradient>{});
      else
        force_pass(mix, std::integral_constant<FusedSums, FusedSums::Strain>{});
    };
    if (phases_.size() == 1 && phases_[0].sediment) {
      if (lagged_rheology_)
        force_pass(std::integral_constant<PhaseMix, PhaseMix::OneHBP>{}, StrainConc{});
      else
        force_pass(std::integral_constant<PhaseMix, PhaseMix::OneHBP>{}, NotFused{});
    } else if (phases_.size() == 1) {
      fused_or_not(One{});  // (water: lagged_rheology_ needs a sediment phase)
    } else if (lagged_rheology_) {
      force_pass(Many{}, StrainConc{});
    } else {
      fused_or_not(Many{});
    }
  });

  // time-step bounds (MODEL.md §9)
  ForceTotals all;  // the threads' slots merged (maxima, the first particle with each, pairs)
  for (const ForceTotals& t : force_totals_) {
    all.sigma = std::max(all.sigma, t.sigma);
    if (t.courant >= 0) all.note_courant(t.courant, t.courant_at);
    if (t.viscous >= 0) all.note_viscous(t.viscous, t.viscous_at);
    all.pairs += t.pairs;
  }
  courant_at_ = all.courant_at;
  viscous_at_ = all.viscous_at;
  std::atomic<double> fmax2_all{0.0}, cmax_all{0.0}, numax_all{std::max(0.0, all.viscous)};
  loop_.ranges(n, [&](std::size_t b, std::size_t e) {
    double f2 = 0, c = 0, nu = 0;
    for (std::size_t i = b; i < e; ++i) {
      if (p.kind[i] != Kind::Fluid) continue;
      f2 = std::max(f2, norm2(p.acc[i]));  // (one square root at the end: the same maximum)
      c = std::max(c, pair_in_.sound[i]);
      // the yield stress outside the laminar term is explicit: its viscosity bounds the step too
      if (!eta_yield_.empty()) nu = std::max(nu, (p.eta[i] + eta_yield_[i]) * pair_in_.inv_rho[i]);
    }
    atomic_max(fmax2_all, f2);
    atomic_max(cmax_all, c);
    atomic_max(numax_all, nu);
  });
  const double fmax2 = fmax2_all.load(), cmax = cmax_all.load(), smax = all.sigma,
               numax = numax_all.load();
  const double fmax = std::sqrt(fmax2);
  bounds_.force = fmax > 0 ? std::sqrt(h / fmax) : HUGE_VAL;
  bounds_.courant = h / (cmax + h * smax);
  // The implicit update is stable at any step, but the viscosities it uses lag the velocities
  // (Picard): numerics.implicit_viscous_factor times the explicit bound keeps that lag small.
  const double visc_factor =
      cfg_.viscous_update == ViscousUpdate::Implicit ? cfg_.implicit_viscous_factor : 1.0;
  bounds_.viscous = numax > 0 && visc_factor > 0 ? visc_factor * 0.125 * h * h / numax : HUGE_VAL;
  // The pairs outside the implicit update's scope (between Newtonian phases, whose nu is a
  // constant of each phase) keep the explicit bound itself.
  if (cfg_.viscous_update == ViscousUpdate::Implicit &&
      cfg_.implicit_scope == ImplicitScope::Sediment)
    for (const PhaseData& ph : phases_)
      if (!ph.sediment && ph.nu > 0)
        bounds_.viscous = std::min(bounds_.viscous, 0.125 * h * h / ph.nu);
  timings_.pairs += all.pairs;
  ++timings_.evaluations;
  timings_.rates +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
}

}  // namespace sedsph
