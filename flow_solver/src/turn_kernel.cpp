#include "turn_kernel.hpp"

#include <cmath>

#include "clones.hpp"

namespace rotor::flow::detail {

// Cloned per target (clones.hpp). The scalar sin calls were a third of the grid-motion time of a
// cyclic-pitch step (two per node and rotation).
ROTOR_CLONES void turn_terms(const double* __restrict f, double a, std::size_t count, double* __restrict s,
                             double* __restrict cm1) {
#pragma omp simd
  for (std::size_t i = 0; i < count; ++i) {
    const double angle = f[i] * a;
    const double h = std::sin(0.5 * angle);
    s[i] = std::sin(angle);
    cm1[i] = -2.0 * h * h;
  }
}

}  // namespace rotor::flow::detail
