#pragma once
// Anderson acceleration (type II, "Anderson mixing") of a fixed-point iteration x <- G(x).
//
// Call sequence per iteration: evaluate g = G(x), then mix(x, g) replaces g by the next iterate
//   x_{k+1} = g_k - dG gamma,   gamma = argmin || f_k - dF gamma ||_2,   f = g - x,
// with dF, dG the differences of the last `depth` residuals and images. For a linear map this is
// equivalent to GMRES on (I - G'); depth 0 leaves g unchanged (plain iteration). The least-squares
// problem is solved through its (Tikhonov-regularised) normal equations; their dot products are summed
// in fixed chunks and then over the chunks in order, so the result does not depend on the number of
// threads.
#include <cstddef>
#include <deque>
#include <vector>

#include "rotor/flow/node_array.hpp"

namespace rotor::flow {

class AndersonMixer {
 public:
  explicit AndersonMixer(int depth) : depth_(depth < 0 ? 0 : depth) {}
  int depth() const { return depth_; }
  /// Forgets the history (the difference vectors are kept for reuse: no reallocation per solve).
  void reset();
  /// x: current iterate, g: G(x) on input, next iterate on output (same size as x). False when g is
  /// left as it came (no history yet, depth 0, or a degenerate history that was reset).
  bool mix(const NodeArray& x, NodeArray& g);

 private:
  int depth_;
  bool have_prev_ = false;
  NodeArray f_, f_prev_, g_prev_;
  std::deque<NodeArray> df_, dg_;
  std::vector<NodeArray> spare_;  // recycled difference vectors
  std::vector<double> partial_;   // per-chunk partial dot products
};

}  // namespace rotor::flow
