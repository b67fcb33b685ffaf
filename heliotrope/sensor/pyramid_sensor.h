#pragma once
/// The four-cell pyramid sun sensor of the paper (docs/specification.md §2): sun direction → four currents.
///
/// A regular truncated four-sided pyramid with a photocell on each lateral face, the faces
/// inclined to the base at β. Face normals in S, eq. (1) (the paper's fourth face, misprinted
/// as "3", is face 4 here):
///   n1 = (cos β, 0, +sin β), n2 = (cos β, 0, −sin β),
///   n3 = (cos β, +sin β, 0), n4 = (cos β, −sin β, 0).
/// For a unit sun vector s = (X, Y, Z): α = arccos X (eq. 3); for α ≥ 90° every current is
/// zero; the illumination coefficient is K = 1 for α ≤ α_M, otherwise eq. (4)
/// K = (1 + tan β tan α_M) / (1 + tan β tan α); cos ε_n = s · n_n (eq. 2); and
/// i_n = 0 if ε_n ≥ ε_PR (total reflection), else I_max K cos ε_n (eq. 5).

#include <Eigen/Core>
#include <array>
#include <optional>
#include <span>

namespace heliotrope::sensor {

/// The paper's sensor parameters. Angles in radians; see ValidatePyramidSensorParams.
struct PyramidSensorParams {
  double beta;     ///< [rad] tilt of each face to the base plane; 0 < β < π/2
  double alpha_m;  ///< [rad] largest α at which no cell is shaded by the baffle; 0 < α_M < π/2
  double eps_pr;   ///< [rad] incidence angle from which a cell gives no current; 0 < ε_PR ≤ π/2
  double i_max;    ///< [current unit] current of a fully lit cell at normal incidence; > 0
};

/// β = arctan √6 (≈ 67.79°), the tilt that puts the paper's α_gr at exactly 60°.
double DefaultBeta();

/// The defaults of docs/specification.md §2: β = arctan √6, α_M = 70°, ε_PR = 85°, I_max = 1.
PyramidSensorParams DefaultPyramidSensorParams();

/// Throws ParameterError (naming the member, beta, alpha_m, eps_pr or i_max, with its value
/// and range in SI) unless every value is finite and in the range of its row of
/// sim::Parameters().
void ValidatePyramidSensorParams(const PyramidSensorParams& params);

/// α_gr = arccot(√2 cot β) = arctan(tan β / √2): up to this off-boresight angle the paper's
/// recovery is exact for every azimuth (docs/specification.md §3). [rad]
double AlphaGr(double beta);

/// The smallest ε_PR for which no single lit face occurs at α ≤ α_gr:
/// arccos(cos α_gr · cos β) (docs/specification.md §3; ≈ 79.1° for the default β). [rad]
double MinEpsPrWithoutSingleFace(double beta);

/// The four photocell currents i1…i4, in the unit of I_max.
using Currents = std::array<double, 4>;

/// A validated, immutable sensor with its derived constants. Cheap to copy; share freely
/// across threads.
class PyramidSensor {
 public:
  /// Validates `params` (throws ParameterError) and precomputes the face normals.
  explicit PyramidSensor(const PyramidSensorParams& params);

  const PyramidSensorParams& params() const { return params_; }
  /// Unit face normals n1…n4 in S, eq. (1).
  const std::array<Eigen::Vector3d, 4>& normals() const { return normals_; }
  double cos_beta() const { return cos_beta_; }
  double sin_beta() const { return sin_beta_; }
  /// cos ε_PR: a face is dark when cos ε_n ≤ this.
  double cos_eps_pr() const { return cos_eps_pr_; }
  double tan_beta() const { return tan_beta_; }
  /// cos α_M: the Sun is unshaded when X = cos α ≥ this.
  double cos_alpha_m() const { return cos_alpha_m_; }
  /// 1 + tan β tan α_M, the shading law's numerator (eq. 4).
  double k_numerator() const { return k_numerator_; }

  /// Illumination coefficient K for a sun vector with boresight component X = cos α
  /// (eq. 4): 1 for α ≤ α_M, the shading law above it, 0 for α ≥ 90°.
  double IlluminationFromCosAlpha(double cos_alpha) const;

 private:
  PyramidSensorParams params_;
  std::array<Eigen::Vector3d, 4> normals_;
  double cos_beta_;
  double sin_beta_;
  double tan_beta_;
  double cos_alpha_m_;
  double k_numerator_;  // 1 + tan β tan α_M
  double cos_eps_pr_;
};

/// Currents for a unit sun vector in S (the paper's algorithm, steps 1-5).
/// \warning `sun_S` must be unit; use NormalizeSunVector on untrusted input. The Sun is out
/// of view (all currents zero) when X ≤ cos 90° as the double computes it, i.e. α ≥ 90°.
/// Pure, allocation-free.
Currents MeasureCurrents(const PyramidSensor& sensor, const Eigen::Vector3d& sun_S);

/// MeasureCurrents with the illumination coefficient K already known (K = 0: all zero), for
/// studies that sweep many azimuths at one α. `k` must be IlluminationFromCosAlpha(X).
Currents MeasureCurrentsWithIllumination(const PyramidSensor& sensor, const Eigen::Vector3d& sun_S,
                                         double k);

/// MeasureCurrents for many directions in one call: `sun_rows` holds n directions in S as rows
/// (x, y, z), of any length, and `currents_rows` (4 n values) receives each row's i1…i4. Each
/// row's currents equal MeasureCurrents(sensor, TryNormalize(row)) bit for bit. Returns the
/// index of the first row that is zero or has a non-finite component, or nothing when every
/// row is a direction; from that row on `currents_rows` is unspecified. Branch-free over the
/// rows, so directions in random order cost no mispredicted branches. Allocation-free.
/// \pre sun_rows.size() is a multiple of 3 and currents_rows.size() == 4 · sun_rows.size() / 3.
std::optional<long> MeasureCurrentsRows(const PyramidSensor& sensor,
                                        std::span<const double> sun_rows,
                                        std::span<double> currents_rows);

/// Currents for the Sun at off-boresight angle α and azimuth φ (eq. 6). α ≥ π/2 gives
/// zero currents exactly, as the paper's step 2 says, whatever cos α rounds to.
Currents MeasureCurrentsAt(const PyramidSensor& sensor, double alpha, double phi);

/// The unit vector along `v`. Throws std::invalid_argument naming the components when `v`
/// has a non-finite component or is zero.
Eigen::Vector3d NormalizeSunVector(const Eigen::Vector3d& v);

}  // namespace heliotrope::sensor
