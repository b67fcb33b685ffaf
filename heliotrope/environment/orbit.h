#pragma once
/// A two-body Keplerian orbit about the Moon or the Earth (docs/environment.md, "Orbit"):
/// exact propagation by Kepler's equation M = E - e sin E (no integrator, so no drift), for
/// elliptic orbits 0 <= e < 1, from classical elements in the central body's inertial frame
/// N (axes of the ICRF, origin at the body's centre).

#include <Eigen/Core>

#include "heliotrope/environment/environment.h"

namespace heliotrope::environment {

/// [km, km/s] A position and velocity in N.
struct OrbitState {
  Eigen::Vector3d r_km = Eigen::Vector3d::Zero();    ///< [km] from the central body's centre
  Eigen::Vector3d v_km_s = Eigen::Vector3d::Zero();  ///< [km/s] in N
};

/// [km³/s²] The gravitational parameter and [km] the radius of the Moon or the Earth
/// (environment.h's constants; kNone is taken as the Moon).
double BodyMuKm3S2(Body body);
double BodyRadiusKm(Body body);

/// [rad] The eccentric anomaly E of mean anomaly `mean_anomaly_rad` (any finite value) and
/// eccentricity 0 <= e < 1: the root of E - e sin E = M, by Newton's method kept inside a
/// bracket of the root (so it converges for every e < 1), to the last bits of a double.
/// E is in the same turn as M (E - M is in [-e, e]).
double SolveKepler(double mean_anomaly_rad, double e);

/// The orbit of elements `params` (semi-major axis, eccentricity, inclination, RAAN, argument
/// of periapsis, true anomaly at the epoch; central_body is not read) about a body of
/// gravitational parameter `mu_km3_s2`. Immutable; At() is pure and allocation-free.
class KeplerOrbit {
 public:
  /// Throws ParameterError ("orbit.<member>") for a semi-major axis that is not > 0, an
  /// eccentricity outside [0, 1), a non-finite angle, or a mu that is not > 0.
  KeplerOrbit(const OrbitParams& params, double mu_km3_s2);

  /// [km, km/s] The state `t_s` seconds after the epoch (any finite t, before or after).
  OrbitState At(double t_s) const;

  double period_s() const { return period_s_; }          ///< [s] 2π sqrt(a³/mu)
  double mu_km3_s2() const { return mu_km3_s2_; }        ///< [km³/s²]
  double semi_major_axis_km() const { return a_km_; }    ///< [km]
  double eccentricity() const { return e_; }             ///< [-]

 private:
  double mu_km3_s2_;
  double a_km_;
  double e_;
  double b_km_;                 // [km] semi-minor axis a sqrt(1 - e²)
  double n_rad_s_;              // [rad/s] mean motion sqrt(mu / a³)
  double period_s_;             // [s]
  double mean_anomaly0_rad_;    // [rad] at the epoch, in [-π, π)
  Eigen::Vector3d p_N_;         // [-] unit, towards the periapsis
  Eigen::Vector3d q_N_;         // [-] unit, 90° ahead of it in the orbit plane
};

}  // namespace heliotrope::environment
