#pragma once
// Internal: the sines of the node rotations of the grid motion over a row of nodes, in their own
// translation unit so that the sin calls vectorise (see CMakeLists.txt).
#include <cstddef>

namespace rotor::flow::detail {

/// Rotation by the angle f[i] a for i in [0, count): s[i] = sin(f[i] a) and cm1[i] = cos(f[i] a) - 1,
/// as -2 sin^2(f[i] a / 2) (accurate for small angles). A zero angle gives exact zeros.
void turn_terms(const double* f, double a, std::size_t count, double* s, double* cm1);

}  // namespace rotor::flow::detail
