#include "core/particles.hpp"

namespace sedsph {

namespace {
template <class T>
void permute_field(std::vector<T>& v, const std::vector<std::uint32_t>& perm, std::vector<T>& tmp) {
  tmp.resize(v.size());
  for (std::size_t i = 0; i < perm.size(); ++i) tmp[i] = v[perm[i]];
  v.swap(tmp);
}
template <class T>
void compact_field(std::vector<T>& v, const std::vector<std::uint8_t>& flag) {
  std::size_t k = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!flag[i]) v[k++] = v[i];
  v.resize(k);
}
}  // namespace

void Particles::resize(std::size_t n) {
  for_each_state_field(*this, [n](auto& v) { v.resize(n); });
  press.resize(n); acc.resize(n); drho.resize(n); xsph.resize(n); shear_rate.resize(n);
  eta.resize(n); tau_y.resize(n); conc.resize(n); sps.resize(n);
}

void Particles::push(const Vec& x, const Vec& u, double rho_, double m, Kind k, std::uint8_t ph) {
  const std::size_t i = size();
  resize(i + 1);
  pos[i] = x; vel[i] = u; rho[i] = rho_; mass[i] = m; kind[i] = k; phase[i] = ph;
  id[i] = static_cast<std::uint32_t>(i);
  pos0[i] = x; vel0[i] = u; rho0[i] = rho_;
}

void Particles::permute(const std::vector<std::uint32_t>& perm) {
  // One scratch buffer per element type, reused across fields.
  std::vector<Vec> tv; std::vector<double> td; std::vector<Kind> tk;
  std::vector<std::uint8_t> t8; std::vector<std::uint16_t> t16; std::vector<std::uint32_t> t32;
  std::vector<SymTensor> ts;
  for_each_state_field(*this, [&](auto& v) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    if constexpr (std::is_same_v<T, Vec>) permute_field(v, perm, tv);
    else if constexpr (std::is_same_v<T, double>) permute_field(v, perm, td);
    else if constexpr (std::is_same_v<T, Kind>) permute_field(v, perm, tk);
    else if constexpr (std::is_same_v<T, std::uint8_t>) permute_field(v, perm, t8);
    else if constexpr (std::is_same_v<T, std::uint16_t>) permute_field(v, perm, t16);
    else if constexpr (std::is_same_v<T, SymTensor>) permute_field(v, perm, ts);
    else permute_field(v, perm, t32);
  });
}

std::size_t Particles::remove_if_flagged(const std::vector<std::uint8_t>& flag) {
  const std::size_t before = size();
  for_each_state_field(*this, [&](auto& v) { compact_field(v, flag); });
  resize(pos.size());
  return before - size();
}

}  // namespace sedsph
