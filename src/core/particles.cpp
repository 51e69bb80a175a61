#include "core/particles.hpp"

#include <functional>

#include "core/threads.hpp"

namespace sedsph {

namespace {
// new v[i] = old v[perm[i]], in place along the permutation's cycles (each given by its first
// index): no scratch copy of a field is allocated or kept. Walking a cycle forwards reads each
// old value before it is overwritten; the last index of the cycle takes the first one's.
template <class T>
void permute_field(std::vector<T>& v, const std::vector<std::uint32_t>& perm,
                   const std::vector<std::uint32_t>& cycles) {
  for (const std::uint32_t first : cycles) {
    const T keep = v[first];
    std::uint32_t i = first;
    for (std::uint32_t next = perm[i]; next != first; i = next, next = perm[i]) v[i] = v[next];
    v[i] = keep;
  }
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
  press.resize(n);
  acc.resize(n);
  drho.resize(n);
  eta.resize(n);
  if (position_correction) pos_correction.resize(n);
  if (rheology_fields) {
    shear_rate.resize(n);
    tau_y.resize(n);
    conc.resize(n);
    stress.resize(n);
  }
}

void Particles::reserve(std::size_t n) {
  for_each_state_field(*this, [n](auto& v) { v.reserve(n); });
  press.reserve(n);
  acc.reserve(n);
  drho.reserve(n);
  eta.reserve(n);
  if (position_correction) pos_correction.reserve(n);
  if (rheology_fields) {
    shear_rate.reserve(n);
    tau_y.reserve(n);
    conc.reserve(n);
    stress.reserve(n);
  }
}

void Particles::shrink_to_fit() {
  for_each_state_field(*this, [](auto& v) { v.shrink_to_fit(); });
  press.shrink_to_fit();
  acc.shrink_to_fit();
  drho.shrink_to_fit();
  pos_correction.shrink_to_fit();
  eta.shrink_to_fit();
  shear_rate.shrink_to_fit();
  tau_y.shrink_to_fit();
  conc.shrink_to_fit();
  stress.shrink_to_fit();
}

namespace {
// An optional field: sized to n (new entries zero) or dropped with its memory freed.
template <class... T>
void keep_or_free(bool keep, std::size_t n, std::vector<T>&... v) {
  if (keep)
    (v.resize(n), ...);
  else
    (std::vector<T>().swap(v), ...);
}
}  // namespace

void Particles::keep_rheology_fields(bool keep) {
  rheology_fields = keep;
  keep_or_free(keep, size(), shear_rate, tau_y, conc, stress);
}
void Particles::keep_lagged_sps(bool keep) {
  lagged_sps = keep;
  keep_or_free(keep, size(), sps_lagged);
}
void Particles::keep_lagged_rheology(bool keep) {
  lagged_rheology = keep;
  keep_or_free(keep, size(), shear_lagged, conc_lagged);
}
void Particles::keep_viscous_guess(bool keep) {
  viscous_guess = keep;
  keep_or_free(keep, size(), viscous_rate);
}
void Particles::keep_pore_state(bool keep) {
  pore_state = keep;
  keep_or_free(keep, size(), phi, p_excess);
}
void Particles::keep_background(bool keep) {
  background = keep;
  keep_or_free(keep, size(), p_background);
}
void Particles::keep_wall_geometry(bool keep) {
  wall_geometry = keep;
  keep_or_free(keep, size(), normal, wall_dist, spacing);
}
void Particles::keep_position_correction(bool keep) {
  position_correction = keep;
  keep_or_free(keep, size(), pos_correction);
}

void Particles::push(const Vec& x, const Vec& u, double rho_, double m, Kind k, std::uint8_t ph) {
  const std::size_t i = size();
  resize(i + 1);
  pos[i] = x;
  vel[i] = u;
  rho[i] = rho_;
  mass[i] = m;
  kind[i] = k;
  phase[i] = ph;
  id[i] = static_cast<std::uint32_t>(i);
  pos0[i] = x;
  vel0[i] = u;
  rho0[i] = rho_;
}

void Particles::permute(const std::vector<std::uint32_t>& perm) {
  // The fields are independent: in parallel, one field per task (a loop per field would fork the
  // threads 18 times for a few microseconds of work each). The task list keeps its storage.
  // (The worker threads reach it through this reference: by name they would see their own copy.)
  // The cycles (of two or more indices) once for all fields; after the first sort by cell most
  // particles stay where they are.
  thread_local std::vector<std::uint32_t> cycle_storage;
  thread_local std::vector<std::uint8_t> seen_storage;
  std::vector<std::uint32_t>& cycles = cycle_storage;
  std::vector<std::uint8_t>& seen = seen_storage;
  cycles.clear();
  seen.assign(perm.size(), 0);
  for (std::uint32_t i = 0; i < perm.size(); ++i) {
    if (seen[i] || perm[i] == i) continue;
    cycles.push_back(i);
    for (std::uint32_t k = i; !seen[k]; k = perm[k]) seen[k] = 1;
  }
  thread_local std::vector<std::function<void()>> task_storage;
  std::vector<std::function<void()>>& jobs = task_storage;
  jobs.clear();
  for_each_state_field(*this, [&](auto& v) {
    jobs.emplace_back([&v, &perm, &cycles] { permute_field(v, perm, cycles); });
  });
  const int njobs = static_cast<int>(jobs.size());
#pragma omp parallel for schedule(dynamic, 1) if (perm.size() >= kParallelLoopMin)
  for (int k = 0; k < njobs; ++k) jobs[k]();
}

std::size_t Particles::remove_if_flagged(const std::vector<std::uint8_t>& flag) {
  const std::size_t before = size();
  for_each_state_field(*this, [&](auto& v) { compact_field(v, flag); });
  resize(pos.size());
  return before - size();
}

}  // namespace sedsph
