#pragma once
/// Angles and the sun-direction parametrisation of the sensor frame (docs/specification.md §1).
///
/// Inside the library every angle is in radians; degrees appear only in names that say so.
/// The sensor frame S has +X on the boresight; the Sun's off-boresight angle α satisfies
/// cos α = X (paper eq. 3) and its azimuth φ runs from +Y towards +Z, so
/// X = cos α, Y = sin α cos φ, Z = sin α sin φ (paper eq. 6).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <optional>

namespace heliotrope {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kHalfPi = std::numbers::pi / 2.0;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

constexpr double DegToRad(double deg) { return deg * (kPi / 180.0); }
constexpr double RadToDeg(double rad) { return rad * (180.0 / kPi); }

/// Wraps an angle to [−π, π).
inline double WrapPi(double angle) {
  double wrapped = std::remainder(angle, kTwoPi);  // in [−π, π]
  return wrapped >= kPi ? wrapped - kTwoPi : wrapped;
}

/// Wraps an angle to [0, 2π).
inline double WrapTwoPi(double angle) {
  double wrapped = std::fmod(angle, kTwoPi);
  if (wrapped < 0.0) wrapped += kTwoPi;
  return wrapped >= kTwoPi ? 0.0 : wrapped;
}

/// Angle between two vectors, atan2(|a×b|, a·b): accurate for tiny and for near-π angles,
/// unlike acos of the dot product. Zero when either vector is zero.
inline double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

/// The unit vector along `v`, or nothing when `v` is zero or has a non-finite component.
/// Scales by the largest component first, so that huge or subnormal components neither
/// overflow nor underflow when squared.
inline std::optional<Eigen::Vector3d> TryNormalize(const Eigen::Vector3d& v) {
  if (!v.allFinite()) return std::nullopt;
  // Fast path: a squared norm well inside the normal range cannot have lost precision.
  const double norm2 = v.squaredNorm();
  if (norm2 > 1e-280 && norm2 < 1e280) return v / std::sqrt(norm2);
  const double largest = v.cwiseAbs().maxCoeff();
  if (!(largest > 0.0)) return std::nullopt;
  const Eigen::Vector3d scaled = v / largest;
  return scaled / scaled.norm();
}

/// Unit sun vector in S from the off-boresight angle α and the azimuth φ (paper eq. 6).
inline Eigen::Vector3d SunFromAngles(double alpha, double phi) {
  const double s = std::sin(alpha);
  return {std::cos(alpha), s * std::cos(phi), s * std::sin(phi)};
}

/// Off-boresight angle α ∈ [0, π] of a unit sun vector in S (paper eq. 3), computed as
/// atan2(√(Y²+Z²), X) so that it stays accurate near the boresight.
inline double OffBoresightAngle(const Eigen::Vector3d& sun_S) {
  return std::atan2(std::hypot(sun_S.y(), sun_S.z()), sun_S.x());
}

/// Azimuth φ ∈ [0, 2π) of a sun vector in S, from +Y towards +Z. On the boresight, where the
/// azimuth is undefined, it is 0.
inline double Azimuth(const Eigen::Vector3d& sun_S) {
  return WrapTwoPi(std::atan2(sun_S.z(), sun_S.y()));
}

}  // namespace heliotrope
