#pragma once
// Degree-of-freedom layout shared by every part of the structure solver.
//
// Frame: hub rotating frame of DESIGN.md section 3 (x radial along the undeformed pitch axis, y in the rotor
// plane toward the leading edge, z up along the shaft; rotation Omega about +z). Per node six DOF in this
// order: u, v, w [m] (translations along x, y, z) and theta_x, theta_y, theta_z [rad] (rotation vector
// components; theta_x is elastic twist, nose up positive). Beam slopes: w' = -theta_y, v' = theta_z.
// Full-vector index of (node n, dof d) is 6 n + d; node 0 is the root (clamp or hinge).

namespace rotor::structure {

inline constexpr int kDofsPerNode = 6;

enum Dof : int { kU = 0, kV = 1, kW = 2, kThetaX = 3, kThetaY = 4, kThetaZ = 5 };

constexpr int dof_index(int node, Dof d) { return kDofsPerNode * node + d; }

// Outcome of a numerical procedure. Numerical failure is a value, never an exception (style.md section 5).
enum class Status { kSuccess, kNotConverged, kDiverged, kSingular };

constexpr const char* to_string(Status s) {
  switch (s) {
    case Status::kSuccess:
      return "success";
    case Status::kNotConverged:
      return "not converged";
    case Status::kDiverged:
      return "diverged (non-finite values)";
    case Status::kSingular:
      return "singular or failed factorisation";
  }
  return "unknown";
}

}  // namespace rotor::structure
