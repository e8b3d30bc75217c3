#pragma once
// Basic value types of the flow solver (rotor::flow).
//
// Internal non-dimensionalisation (used by Grid, PotentialSolver and all "nd" quantities):
//   length by the chord c, velocity by the free-stream speed of sound a_inf, density by rho_inf,
//   time by c / a_inf, pressure by rho_inf a_inf^2. The potential Phi is the ABSOLUTE potential
//   (air at rest far away, Phi -> 0), expressed in the blade-fixed frame.
// Frames (DESIGN.md section 3): hub rotating frame, x radial along the undeformed pitch axis,
//   y toward the leading edge (direction of rotation), z up (thrust +z), rotation Omega about +z.
//   The 2-D (airfoil) mode uses the same axes: the section lies in the y-z plane, the airfoil moves
//   toward +y through still air, the span is x.
#include <cmath>
#include <cstdint>

namespace rotor::flow {

inline constexpr double kGamma = 1.4;
inline constexpr double kPi = 3.14159265358979323846;

struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;
  constexpr Vec3() = default;
  constexpr Vec3(double a, double b, double c) : x(a), y(b), z(c) {}
  constexpr Vec3& operator+=(const Vec3& o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  constexpr Vec3& operator-=(const Vec3& o) {
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
  constexpr Vec3& operator*=(double s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
};
constexpr Vec3 operator+(Vec3 a, const Vec3& b) { return a += b; }
constexpr Vec3 operator-(Vec3 a, const Vec3& b) { return a -= b; }
constexpr Vec3 operator-(const Vec3& a) { return {-a.x, -a.y, -a.z}; }
constexpr Vec3 operator*(double s, Vec3 a) { return a *= s; }
constexpr Vec3 operator*(Vec3 a, double s) { return a *= s; }
constexpr double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

/// Numerical outcome of a solve or step. Numerical failure is reported, never thrown.
enum class SolveStatus : std::uint8_t {
  Ok,            ///< converged to the requested tolerance (or step completed)
  NotConverged,  ///< iteration budget exhausted, solution finite
  NonFinite,     ///< NaN/Inf detected; the state was restored to the last good level
  Diverged,      ///< residual grew beyond the divergence limit; state restored
};
const char* to_string(SolveStatus s);

/// Far-field boundary condition on the outer C boundary and the outer radial plane.
enum class FarFieldType : std::uint8_t {
  Dirichlet,       ///< Phi = Phi_ff (0 in 3-D; compressible vortex of the wake-end circulation in 2-D)
  Characteristic,  ///< first-order non-reflecting: Phi_t + q_t . grad Phi + (q_n + a) Phi_n = 0 (q the
                   ///< relative velocity; the tangential convection upwind, 3-D grids only); Dirichlet
                   ///< on supersonic inflow
  Fixed,           ///< boundary values are held at whatever the caller set (verification grids)
};

/// Reference speed for Cp and the load coefficients.
enum class CpReference : std::uint8_t {
  FreeStream,    ///< 2-D: M_inf. Rotor: forward-flight speed mu*Omega*R (falls back to tip speed in hover)
  LocalSection,  ///< onset speed of the section |V_frame| at its pitch axis (Omega r in hover)
  Tip,           ///< Omega R (2-D: M_inf)
};

enum class TimeScheme : std::uint8_t { BDF1, BDF2 };

}  // namespace rotor::flow
