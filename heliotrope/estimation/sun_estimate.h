#pragma once
/// What every sun-direction estimator returns, the checks on its input currents that all
/// estimators share, and the interface they implement (docs/specification.md §3).

#include <Eigen/Core>
#include <array>
#include <string>
#include <string_view>

#include "heliotrope/math/angles.h"
#include "heliotrope/sensor/pyramid_sensor.h"

namespace heliotrope::estimation {

/// Relative tolerance above I_max before a current counts as over range: a reading up to
/// I_max·(1 + kOverRangeTolerance) is accepted (and treated as at most I_max).
inline constexpr double kOverRangeTolerance = 1e-6;

/// [× I_max] The consistency tolerance of the estimators that fit the model when none is
/// given: what the default configuration's sensor specification allows (docs/estimators.md).
inline constexpr double kDefaultConsistencyTolerance = 0.044;

/// Throws ParameterError ("consistency_tolerance") unless `tolerance` is finite and > 0.
void ValidateConsistencyTolerance(double tolerance);

enum class EstimateStatus {
  kOk,         ///< sun_S is the estimate
  kNoSun,      ///< all four currents are zero: the Sun is out of the field of view
  kNotFinite,  ///< a current is NaN or infinite
  kNegative,   ///< a current is below zero
  kOverRange,  ///< a current exceeds I_max by more than kOverRangeTolerance
  /// Good currents that no Sun direction gives: the best fit of the sensor model misses them
  /// by more than the estimator's consistency tolerance (`residual`). Only the estimators that
  /// fit the model (model, tracking) say so; the paper's and wls answer as they always do.
  kInconsistent,
  /// No reading to use (no face lit, or one that no direction fits, as when an eclipse's
  /// penumbra dims the cells) while a track says the Sun is well inside the field of view:
  /// sun_S is the track propagated with the gyro, steered by like an estimate. Only the
  /// tracking estimator says so (docs/control.md, "Coasting"), for at most its coasting time.
  kCoasting,
};

/// A face's number (0…3) when `face` names one, false for every other value, -1 (no face
/// excluded) included. Where an estimator takes an excluded face, a value that names none
/// means all four cells are used.
inline bool NamesFace(int face) { return face >= 0 && face < 4; }

/// Throws ParameterError ("excluded_face") unless `face` is -1 (none) or a face, 0…3: for
/// whatever sets an excluded face from outside the library (a configuration, a command line).
void ValidateExcludedFace(int face);

/// The status as written in JSON and CSV: "ok", "no_sun", "not_finite", "negative",
/// "over_range", "inconsistent", "coasting".
std::string_view StatusName(EstimateStatus status);

struct SunEstimate {
  Eigen::Vector3d sun_S{1.0, 0.0, 0.0};  ///< [-] unit sun vector in S; the boresight unless ok
  int lit = 0;                           ///< number of faces with a non-zero current, 0…4
  EstimateStatus status = EstimateStatus::kNoSun;
  int bad_face = -1;  ///< for a bad-input status, the face (0…3) whose current is bad
  /// [× I_max] For the estimators that fit the model (model, tracking): ModelResidual of the
  /// readings at sun_S when ok; when inconsistent, that of the best fit (which is not
  /// returned: sun_S is the boresight). 0 for the other statuses and the other estimators.
  double residual = 0.0;

  // What estimators that invert the model know besides their pick (others leave these).
  bool unique = true;       ///< only one direction fits all four readings
  double spread_rad = 0.0;  ///< [rad] largest angle between the directions that fit
  int n_candidates = 0;     ///< how many of `candidates` are filled (0: not known)
  std::array<Eigen::Vector3d, 4> candidates;  ///< unit vectors in S that fit; for one lit face
                                              ///< the two ends of the arc that fits
  bool arc = false;             ///< the directions that fit form an arc (one lit face)
  double arc_length_rad = 0.0;  ///< [rad] its length

  bool ok() const { return status == EstimateStatus::kOk; }
  /// [rad] off-boresight angle of sun_S, in [0, π].
  double alpha() const { return OffBoresightAngle(sun_S); }
  /// [rad] azimuth of sun_S, in [0, 2π).
  double phi() const { return Azimuth(sun_S); }
};

/// Checks the four currents face by face, in order: the first face whose current is
/// non-finite, negative or over range decides the status; otherwise all zero gives kNoSun,
/// anything else kOk. On a bad status `bad_face` is set to that face. Pure.
EstimateStatus CheckCurrents(const sensor::Currents& currents, double i_max, int* bad_face);

/// CheckCurrents on the three faces other than `excluded_face` (0…3), whose current is not
/// read at all (it may be anything, NaN included): all three zero gives kNoSun.
EstimateStatus CheckCurrentsExcluding(const sensor::Currents& currents, double i_max,
                                      int excluded_face, int* bad_face);

/// One line saying why an estimate has its status, naming the current and the allowed
/// range ("current i3 = -0.2 is negative; currents must be >= 0"), or for an inconsistent
/// reading the residual and `consistency_tolerance` [× I_max], the estimator's. Empty when ok.
std::string DescribeStatus(const SunEstimate& estimate, const sensor::Currents& currents,
                           double i_max, double consistency_tolerance);

/// [× I_max] How far the sensor model with the Sun at `sun_S` (unit) is from the readings:
/// the largest over the four faces of |i_model − i| / I_max. A face is compared with the
/// nearer of its two states — lit, i_model = I_max K n·s, or dark, i_model = 0 — and a state
/// that the direction lies on the wrong side of the ε_PR cut-off for costs, in addition,
/// I_max K |n·s − cos ε_PR|, the current by which the face is past the cut-off. So the residual
/// is the plain model's miss away from the cut-off, is continuous in `sun_S`, and a face at
/// its cut-off, which noise may light or not, does not count as a miss. Pure, allocation-free,
/// finite for finite currents.
double ModelResidual(const sensor::PyramidSensor& sensor, const sensor::Currents& currents,
                     const Eigen::Vector3d& sun_S);

/// ModelResidual with face `excluded_face` (0…3) left out: its current is unknown, so it costs
/// nothing, whatever it reads; a value that names no face (-1) is ModelResidual itself.
double ModelResidual(const sensor::PyramidSensor& sensor, const sensor::Currents& currents,
                     const Eigen::Vector3d& sun_S, int excluded_face);

/// What ModelResidual compares each face's reading with [× I_max]: its miss of the lit state
/// and of the dark state, each with its cut-off cost. A face's residual is the smaller of
/// the two; ModelResidual is the largest face's.
struct FaceMisses {
  std::array<double, 4> lit;
  std::array<double, 4> dark;
};
FaceMisses ModelFaceMisses(const sensor::PyramidSensor& sensor, const sensor::Currents& currents,
                           const Eigen::Vector3d& sun_S);
/// The same with face `excluded_face` (0…3) costing nothing: both its misses are 0.
FaceMisses ModelFaceMisses(const sensor::PyramidSensor& sensor, const sensor::Currents& currents,
                           const Eigen::Vector3d& sun_S, int excluded_face);

/// The readings of a good set of currents, as the estimators use them.
struct LitReadings {
  std::array<double, 4> g{};   ///< [-] i_n / I_max, at most 1 (kOverRangeTolerance)
  std::array<int, 4> faces{};  ///< the lit faces (non-zero currents), in order
  int count = 0;               ///< how many are lit
};

/// What every estimator does first: CheckCurrents into `estimate` (status, bad_face) and, when
/// the currents are good, their readings into `readings` and the lit count into
/// estimate->lit. Returns estimate->ok().
bool ReadCurrents(const sensor::Currents& currents, double i_max, SunEstimate* estimate,
                  LitReadings* readings);

/// ReadCurrents without face `excluded_face` (0…3): CheckCurrentsExcluding, and the readings
/// of the other three, the excluded face's g set to 0 and left out of `faces` and `count`
/// (estimate->lit counts the three). A value that names no face is ReadCurrents.
bool ReadCurrentsExcluding(const sensor::Currents& currents, double i_max, int excluded_face,
                           SunEstimate* estimate, LitReadings* readings);

/// The least-squares solution of eq. (5) with all four faces lit, in closed form (docs/specification.md §3):
/// X = Σg / (4 cos β), Y = (g3 − g4) / (2 sin β), Z = (g1 − g2) / (2 sin β). Not normalised.
Eigen::Vector3d FourFaceLeastSquares(const sensor::PyramidSensor& sensor,
                                     const std::array<double, 4>& g);

/// n_n · v = g_n on the lit faces of `readings`, three or four of them (least squares with
/// four: FourFaceLeastSquares), solved for v: the Sun's direction times K, so a common dimming
/// of the readings scales v and keeps its direction. Not normalised. Needs readings.count >= 3.
Eigen::Vector3d LitFacesSolution(const sensor::PyramidSensor& sensor, const LitReadings& readings);

/// One control cycle's input to an estimator: the four currents and, for the estimators
/// that keep a history, the measured body rate expressed in S and the time since the last
/// reading. The snapshot estimators read the currents alone.
struct Reading {
  sensor::Currents currents{};                    ///< [current unit] i1…i4
  Eigen::Vector3d w_S = Eigen::Vector3d::Zero();  ///< [rad/s] measured rate of B in N, in S
  double dt_s = 0.0;                              ///< [s] since the previous reading
  /// The face (0…3) whose current is not to be used (a cell found faulty): its current is
  /// unknown, not zero, and the estimate is made from the other three. -1: all four.
  int excluded_face = -1;
};

/// A run's memory of a stateful estimator (tracking: its track); the snapshot estimators
/// neither read nor write it. One per run, default-constructed at the run's start.
struct EstimatorState {
  bool valid = false;                   ///< a track exists
  Eigen::Vector3d sun_S{1.0, 0.0, 0.0};  ///< [-] the last estimate, unit, in S
  long resets = 0;  ///< times the track restarted from the snapshot (the first start included)
  double coast_s = 0.0;  ///< [s] how long the track has coasted without a reading (tracking)
};

/// Every sun-direction estimator, stateless (paper, wls, model) or stateful (tracking):
/// implementations are immutable after construction, so one instance serves many runs and
/// threads; whatever a run must remember lives in its EstimatorState.
class SunEstimator {
 public:
  virtual ~SunEstimator() = default;
  /// One reading with no history (a stateful estimator answers with its snapshot). Never
  /// returns NaN or a non-unit sun_S, whatever the input. Allocation-free.
  virtual SunEstimate Estimate(const sensor::Currents& currents) const = 0;
  /// The same from three cells: face `excluded_face` (0…3) is left out, its current unknown
  /// (not zero; it is not read, so it may be anything). A value that names no face (-1) is
  /// Estimate(currents), the four-cell call, bit for bit. The same guarantees as Estimate;
  /// `lit` counts the three faces used (docs/estimators.md, "Three cells and a faulty cell").
  SunEstimate Estimate(const sensor::Currents& currents, int excluded_face) const {
    return NamesFace(excluded_face) ? EstimateThreeCells(currents, excluded_face)
                                    : Estimate(currents);
  }
  /// One cycle of a run, `state` the run's, from the cells reading.excluded_face leaves. The
  /// same guarantees as Estimate. The snapshot estimators' is Estimate(reading.currents,
  /// reading.excluded_face), leaving `state` as it is.
  virtual SunEstimate Update(const Reading& reading, EstimatorState* /*state*/) const {
    return Estimate(reading.currents, reading.excluded_face);
  }
  /// The name that selects it (`--estimator NAME`).
  virtual std::string_view name() const = 0;

 protected:
  /// Estimate(currents, excluded_face) for a face 0…3.
  virtual SunEstimate EstimateThreeCells(const sensor::Currents& currents,
                                         int excluded_face) const = 0;
};

/// The unit vector along `v` (TryNormalize); the boresight for a zero or non-finite `v`.
Eigen::Vector3d UnitOrBoresight(const Eigen::Vector3d& v);

}  // namespace heliotrope::estimation
