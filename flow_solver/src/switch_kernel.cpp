#include "switch_kernel.hpp"

#include <algorithm>
#include <cmath>

#include "clones.hpp"

namespace rotor::flow::detail {

namespace {

// softplus_e(x) = e log(1 + exp(x / e)) in the branch-free form max(x, 0) + e log1p(exp(-|x| / e)),
// which neither overflows nor needs a case split, so the loop below is one vector loop (fmax and
// fabs, not std::max and std::abs, which GCC 12 leaves as branches).
inline double softplus(double x, double e, double inv_e) {
  return std::fmax(x, 0.0) + e * std::log1p(std::exp(-std::fabs(x) * inv_e));
}

}  // namespace

// Cloned per target (clones.hpp).
ROTOR_CLONES void switch_from_mach2(double* __restrict v, std::size_t count, double nu_c, double mach_c2,
                                    double smoothing) {
  if (smoothing <= 0) {
    for (std::size_t i = 0; i < count; ++i)
      v[i] = v[i] > 0 ? std::clamp(nu_c * (1.0 - mach_c2 / v[i]), 0.0, 1.0) : 0.0;
    return;
  }
  const double e = smoothing, inv_e = 1.0 / smoothing;
  // Below the band the switch is under 4e-18 e (softplus argument under -40 e at the largest M^2 of
  // the block), lost against any density it weights: such blocks of nodes skip the exp and log1p
  // calls. A block is a fixed run of the row, so the result does not depend on the thread count.
  constexpr std::size_t kBlock = 8;  // one AVX-512 vector
  for (std::size_t b = 0; b < count; b += kBlock) {
    const std::size_t end = std::min(count, b + kBlock);
    double m2_max = 0.0;
    for (std::size_t i = b; i < end; ++i) m2_max = std::fmax(m2_max, v[i]);
    if (!(m2_max > 0) || nu_c * (1.0 - mach_c2 / m2_max) < -40.0 * e) {
      std::fill(v + b, v + end, 0.0);
      continue;
    }
#pragma omp simd
    for (std::size_t i = b; i < end; ++i) {
      // M^2 = 0 (fluid at rest relative to the grid) maps to a huge negative, finite argument: nu = 0
      const double a = softplus(nu_c * (1.0 - mach_c2 / std::fmax(v[i], 1e-30)), e, inv_e);
      v[i] = std::fmax(0.0, a - softplus(a - 1.0, e, inv_e));
    }
  }
}

}  // namespace rotor::flow::detail
