#include "heliotrope/sensor/pyramid_sensor.h"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "heliotrope/core/parameter_error.h"
#include "heliotrope/math/angles.h"
#include "heliotrope/testing/generators.h"

namespace heliotrope::sensor {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

PyramidSensorParams Params(double beta_deg, double alpha_m_deg, double eps_pr_deg,
                           double i_max = 1.0) {
  return {DegToRad(beta_deg), DegToRad(alpha_m_deg), DegToRad(eps_pr_deg), i_max};
}

TEST(PyramidSensorTest, DefaultsAreTheSpecs) {
  const PyramidSensorParams p = DefaultPyramidSensorParams();
  EXPECT_DOUBLE_EQ(std::tan(p.beta), std::sqrt(6.0));
  EXPECT_DOUBLE_EQ(RadToDeg(p.alpha_m), 70.0);
  EXPECT_DOUBLE_EQ(RadToDeg(p.eps_pr), 85.0);
  EXPECT_EQ(p.i_max, 1.0);
}

TEST(PyramidSensorTest, AlphaGrIsSixtyDegreesForTheDefaultBeta) {
  EXPECT_NEAR(RadToDeg(AlphaGr(DefaultBeta())), 60.0, 1e-12);
  // arccot(√2 cot β) directly, as the paper writes it.
  const double beta = DegToRad(50.0);
  EXPECT_NEAR(AlphaGr(beta), kHalfPi - std::atan(std::sqrt(2.0) / std::tan(beta)), 1e-15);
  EXPECT_NEAR(RadToDeg(MinEpsPrWithoutSingleFace(DefaultBeta())), 79.1066, 1e-4);
}

TEST(PyramidSensorTest, NormalsAreEquationOne) {
  const PyramidSensor sensor(DefaultPyramidSensorParams());
  const double c = std::cos(DefaultBeta()), s = std::sin(DefaultBeta());
  EXPECT_TRUE(sensor.normals()[0].isApprox(Eigen::Vector3d(c, 0, s)));
  EXPECT_TRUE(sensor.normals()[1].isApprox(Eigen::Vector3d(c, 0, -s)));
  EXPECT_TRUE(sensor.normals()[2].isApprox(Eigen::Vector3d(c, s, 0)));
  EXPECT_TRUE(sensor.normals()[3].isApprox(Eigen::Vector3d(c, -s, 0)));
}

// Fig. 4: K·cos ε1 with the Sun in the XZ plane at signed α, in closed form.
double Figure4ClosedForm(const PyramidSensorParams& p, double alpha) {
  if (std::abs(alpha) >= kHalfPi) return 0.0;
  if (alpha <= p.beta - p.eps_pr) return 0.0;  // total reflection up to α_2 = β − ε_PR
  if (std::abs(alpha) <= p.alpha_m) return std::cos(alpha - p.beta);
  if (alpha > 0.0) {  // the linear fall of the paper's Fig. 4
    return (1.0 + std::tan(p.beta) * std::tan(p.alpha_m)) * std::cos(p.beta) * std::cos(alpha);
  }
  // Shaded and still lit on the far side (only when β − ε_PR < −α_M).
  return (1.0 + std::tan(p.beta) * std::tan(p.alpha_m)) /
         (1.0 + std::tan(p.beta) * std::tan(-alpha)) * std::cos(alpha - p.beta);
}

class Figure4Test : public ::testing::TestWithParam<PyramidSensorParams> {};

TEST_P(Figure4Test, FaceOneFollowsTheClosedForms) {
  const PyramidSensorParams p = GetParam();
  const PyramidSensor sensor(p);
  int checked = 0;
  for (int k = -9000; k <= 9000; ++k) {
    const double alpha = DegToRad(k * 0.01);
    // Skip points within 1e-9 rad of a breakpoint, where the closed form's branch is a
    // matter of rounding.
    const double breaks[] = {p.beta - p.eps_pr, p.alpha_m, -p.alpha_m};
    bool near_break = false;
    for (double b : breaks) near_break = near_break || std::abs(alpha - b) < 1e-9;
    if (near_break) continue;
    const double phi = alpha >= 0.0 ? kHalfPi : 3.0 * kHalfPi;
    const Currents i = MeasureCurrentsAt(sensor, std::abs(alpha), phi);
    ASSERT_NEAR(i[0] / p.i_max, Figure4ClosedForm(p, alpha), 1e-12) << "alpha = " << k * 0.01;
    ++checked;
  }
  EXPECT_GT(checked, 17990);
}

TEST_P(Figure4Test, DifferenceOfFacesOneAndTwoIsOddInAlpha) {
  const PyramidSensor sensor(GetParam());
  for (int k = 0; k <= 9000; ++k) {
    const double alpha = DegToRad(k * 0.01);
    const Currents plus = MeasureCurrentsAt(sensor, alpha, kHalfPi);
    const Currents minus = MeasureCurrentsAt(sensor, alpha, 3.0 * kHalfPi);
    ASSERT_NEAR(plus[0] - plus[1], -(minus[0] - minus[1]), 1e-15) << "alpha = " << k * 0.01;
  }
}

INSTANTIATE_TEST_SUITE_P(SeveralSensors, Figure4Test,
                         ::testing::Values(DefaultPyramidSensorParams(),
                                           Params(67.79, 70.0, 85.0, 2.5), Params(45.0, 60.0, 80.0),
                                           Params(30.0, 75.0, 89.0), Params(75.0, 40.0, 90.0),
                                           // β − ε_PR < −α_M: the far face is lit while shaded.
                                           Params(20.0, 30.0, 85.0)));

TEST(PyramidSensorTest, JumpAtAlphaTwoIsCosEpsPr) {
  const PyramidSensorParams p = DefaultPyramidSensorParams();
  const PyramidSensor sensor(p);
  const double alpha2 = p.beta - p.eps_pr;  // −17.2°: Sun on the −Z side
  EXPECT_EQ(MeasureCurrentsAt(sensor, -alpha2 + 1e-9, 3.0 * kHalfPi)[0], 0.0);
  EXPECT_NEAR(MeasureCurrentsAt(sensor, -alpha2 - 1e-9, 3.0 * kHalfPi)[0], std::cos(p.eps_pr),
              1e-8);
}

TEST(PyramidSensorTest, SunOnAFaceNormalGivesImax) {
  const PyramidSensor sensor(Params(60.0, 70.0, 85.0, 3.0));
  const Currents i = MeasureCurrents(sensor, sensor.normals()[2]);
  EXPECT_NEAR(i[2], 3.0, 1e-15);
  EXPECT_NEAR(i[0], 3.0 * sensor.normals()[0].dot(sensor.normals()[2]), 1e-15);
}

TEST(PyramidSensorTest, EquationFiveWithoutShadingOrCutoff) {
  const PyramidSensor sensor(Params(60.0, 80.0, 90.0));
  const double cb = std::cos(DegToRad(60.0)), sb = std::sin(DegToRad(60.0));
  const Eigen::Vector3d s = SunFromAngles(DegToRad(10.0), DegToRad(33.0));
  const Currents i = MeasureCurrents(sensor, s);
  EXPECT_NEAR(i[0], s.x() * cb + s.z() * sb, 1e-15);
  EXPECT_NEAR(i[1], s.x() * cb - s.z() * sb, 1e-15);
  EXPECT_NEAR(i[2], s.x() * cb + s.y() * sb, 1e-15);
  EXPECT_NEAR(i[3], s.x() * cb - s.y() * sb, 1e-15);
}

TEST(PyramidSensorTest, IlluminationIsEquationFourAndContinuousAtAlphaM) {
  const PyramidSensorParams p = DefaultPyramidSensorParams();
  const PyramidSensor sensor(p);
  const double tb = std::tan(p.beta);
  for (double alpha_deg : {71.0, 80.0, 89.9}) {
    const double alpha = DegToRad(alpha_deg);
    EXPECT_NEAR(sensor.IlluminationFromCosAlpha(std::cos(alpha)),
                (1.0 + tb * std::tan(p.alpha_m)) / (1.0 + tb * std::tan(alpha)), 1e-12);
  }
  EXPECT_EQ(sensor.IlluminationFromCosAlpha(std::cos(p.alpha_m - 1e-9)), 1.0);
  EXPECT_NEAR(sensor.IlluminationFromCosAlpha(std::cos(p.alpha_m + 1e-9)), 1.0, 1e-8);
  EXPECT_EQ(sensor.IlluminationFromCosAlpha(0.0), 0.0);
}

TEST(PyramidSensorTest, NinetyDegreesAndBeyondGiveNoCurrent) {
  const PyramidSensor sensor(DefaultPyramidSensorParams());
  for (double alpha_deg : {90.0, 90.5, 120.0, 180.0}) {
    for (double phi_deg : {0.0, 45.0, 90.0, 200.0}) {
      const Currents at = MeasureCurrentsAt(sensor, DegToRad(alpha_deg), DegToRad(phi_deg));
      const Currents vec =
          MeasureCurrents(sensor, SunFromAngles(DegToRad(alpha_deg), DegToRad(phi_deg)));
      for (int n = 0; n < 4; ++n) {
        EXPECT_EQ(at[n], 0.0);
        EXPECT_EQ(vec[n], 0.0);
      }
    }
  }
}

TEST(PyramidSensorTest, CurrentsScaleWithImax) {
  const PyramidSensor one(Params(60.0, 70.0, 85.0, 1.0));
  const PyramidSensor seven(Params(60.0, 70.0, 85.0, 7.0));
  const Eigen::Vector3d s = SunFromAngles(DegToRad(75.0), DegToRad(20.0));
  const Currents a = MeasureCurrents(one, s), b = MeasureCurrents(seven, s);
  for (int n = 0; n < 4; ++n) EXPECT_NEAR(b[n], 7.0 * a[n], 1e-15);
}

RC_GTEST_PROP(PyramidSensorProperty, CurrentsAreFiniteAndWithinRange, ()) {
  const PyramidSensor sensor(DefaultPyramidSensorParams());
  const Eigen::Vector3d s = *testing::SunInBand(0.0, kPi);
  const Currents i = MeasureCurrents(sensor, s);
  for (double current : i) {
    RC_ASSERT(std::isfinite(current));
    RC_ASSERT(current >= 0.0);
    RC_ASSERT(current <= 1.0 + 1e-15);
  }
  // A lit face sees the Sun at an incidence below ε_PR.
  for (int n = 0; n < 4; ++n) {
    if (i[n] > 0.0) RC_ASSERT(s.dot(sensor.normals()[n]) > std::cos(DegToRad(85.0)));
  }
}

struct BadParam {
  const char* field;
  PyramidSensorParams params;
};

class BadParamTest : public ::testing::TestWithParam<BadParam> {};

TEST_P(BadParamTest, NamesTheFieldTheValueAndTheRange) {
  try {
    PyramidSensor sensor(GetParam().params);
    FAIL() << "accepted";
  } catch (const ParameterError& error) {
    EXPECT_EQ(error.field(), GetParam().field);
    const std::string what = error.what();
    EXPECT_NE(what.find(GetParam().field), std::string::npos) << what;
    // The range: "0 < beta < ..." for a bounded value, "i_max > 0" for one bounded below.
    EXPECT_TRUE(what.find("0 <") != std::string::npos || what.find("> 0") != std::string::npos)
        << what;
  }
}

INSTANTIATE_TEST_SUITE_P(OutOfRange, BadParamTest,
                         ::testing::Values(BadParam{"beta", Params(0.0, 70, 85)},
                                           BadParam{"beta", Params(90.0, 70, 85)},
                                           BadParam{"beta", Params(kNaN, 70, 85)},
                                           BadParam{"alpha_m", Params(60, -1.0, 85)},
                                           BadParam{"alpha_m", Params(60, 90.0, 85)},
                                           BadParam{"alpha_m", Params(60, kInf, 85)},
                                           BadParam{"eps_pr", Params(60, 70, 0.0)},
                                           BadParam{"eps_pr", Params(60, 70, 90.0001)},
                                           BadParam{"i_max", Params(60, 70, 85, 0.0)},
                                           BadParam{"i_max", Params(60, 70, 85, -1.0)},
                                           BadParam{"i_max", Params(60, 70, 85, kInf)},
                                           BadParam{"i_max", Params(60, 70, 85, kNaN)}));

TEST(PyramidSensorTest, RightAngleEpsPrIsAllowed) {
  EXPECT_NO_THROW(PyramidSensor(Params(60.0, 70.0, 90.0)));
}

TEST(PyramidSensorTest, NormalizeSunVectorRejectsZeroAndNonFinite) {
  EXPECT_THROW(NormalizeSunVector(Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(NormalizeSunVector({kNaN, 0, 1}), std::invalid_argument);
  EXPECT_THROW(NormalizeSunVector({0, kInf, 1}), std::invalid_argument);
  try {
    NormalizeSunVector(Eigen::Vector3d::Zero());
    FAIL() << "the zero vector was normalised";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("zero"), std::string::npos);
  }
  EXPECT_TRUE(NormalizeSunVector({0, 0, 1e-310}).isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(NormalizeSunVector({3e307, 4e307, 0}).isApprox(Eigen::Vector3d(0.6, 0.8, 0)));
}

// The rows' currents, each as MeasureCurrents gives it for the row made unit; false when
// a row is not a direction.
bool RowByRow(const PyramidSensor& sensor, const std::vector<double>& rows,
              std::vector<double>* currents) {
  currents->clear();
  for (std::size_t i = 0; i < rows.size(); i += 3) {
    const auto unit = TryNormalize(Eigen::Vector3d(rows[i], rows[i + 1], rows[i + 2]));
    if (!unit) return false;
    const Currents c = MeasureCurrents(sensor, *unit);
    currents->insert(currents->end(), c.begin(), c.end());
  }
  return true;
}

TEST(PyramidSensorTest, RowsAreMeasureCurrentsBitForBit) {
  // Directions of every length (the tiny and huge ones off TryNormalize's fast path, in
  // some blocks only), over the whole sphere, for the paper's sensor and another.
  std::mt19937_64 random(11);
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<int> scale(-300, 300);
  for (const PyramidSensorParams& params :
       {DefaultPyramidSensorParams(), Params(50, 30, 90, 2.5)}) {
    const PyramidSensor sensor(params);
    std::vector<double> rows(3 * 5000);
    for (double& v : rows) v = normal(random);
    for (std::size_t i = 0; i < 3000; i += 3) {  // the first blocks: every length
      const double s = std::pow(10.0, scale(random));
      for (std::size_t k = 0; k < 3; ++k) rows[i + k] *= s;
    }
    // The edges: the boresight and its opposite, α = 90° as the double has it, signed
    // zeros, the face normals, α_M and the cut-off ε_PR on face 1.
    const double half_pi_cos = std::cos(kHalfPi);
    std::vector<Eigen::Vector3d> edges = {
        {1, 0, 0},
        {-1, 0, 0},
        {0, 1, 0},
        {half_pi_cos, 1, 0},
        {-0.0, 1, 0},
        {1, -0.0, -0.0},
        {-0.0, -0.0, 1},
        {std::cos(params.alpha_m), std::sin(params.alpha_m), 0},
        {std::cos(params.beta + params.eps_pr), 0, std::sin(params.beta + params.eps_pr)}};
    for (const Eigen::Vector3d& n : sensor.normals()) edges.push_back(n);
    for (std::size_t e = 0; e < edges.size(); ++e) {
      for (int k = 0; k < 3; ++k) rows[3 * (4000 + e) + static_cast<std::size_t>(k)] = edges[e][k];
    }
    // The normals' layout MeasureCurrentsRows writes its dots for.
    const double cb = sensor.cos_beta(), sb = sensor.sin_beta();
    EXPECT_EQ(sensor.normals()[0], Eigen::Vector3d(cb, 0, sb));
    EXPECT_EQ(sensor.normals()[1], Eigen::Vector3d(cb, 0, -sb));
    EXPECT_EQ(sensor.normals()[2], Eigen::Vector3d(cb, sb, 0));
    EXPECT_EQ(sensor.normals()[3], Eigen::Vector3d(cb, -sb, 0));
    std::vector<double> expected;
    ASSERT_TRUE(RowByRow(sensor, rows, &expected));
    std::vector<double> got(expected.size(), -1.0);
    EXPECT_EQ(MeasureCurrentsRows(sensor, rows, got), std::nullopt);
    EXPECT_EQ(std::memcmp(got.data(), expected.data(), got.size() * sizeof(double)), 0);
  }
}

TEST(PyramidSensorTest, RowsNameTheFirstRowThatIsNoDirection) {
  const PyramidSensor sensor(DefaultPyramidSensorParams());
  for (const Eigen::Vector3d& bad : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, kNaN, 0),
                                     Eigen::Vector3d(kInf, 0, 0), Eigen::Vector3d(0, 0, -kInf)}) {
    for (const long at : {0L, 255L, 256L, 700L}) {
      std::vector<double> rows(3 * 1000, 0.5), currents(4 * 1000);
      for (int k = 0; k < 3; ++k) rows[static_cast<std::size_t>(3 * at + k)] = bad[k];
      rows[3 * 900] = 0.0, rows[3 * 900 + 1] = 0.0, rows[3 * 900 + 2] = 0.0;  // a later one
      rows[3 * 100] = 1e-200;  // off the fast path, in a block before the bad row's
      EXPECT_EQ(MeasureCurrentsRows(sensor, rows, currents), at) << bad.transpose();
      // The rows before it are measured.
      std::vector<double> before(rows.begin(), rows.begin() + 3 * at), expected;
      ASSERT_TRUE(RowByRow(sensor, before, &expected));
      EXPECT_TRUE(expected.empty() ||
                  std::memcmp(currents.data(), expected.data(),
                              expected.size() * sizeof(double)) == 0);
    }
  }
  std::vector<double> none;
  EXPECT_EQ(MeasureCurrentsRows(sensor, none, none), std::nullopt);
}

}  // namespace
}  // namespace heliotrope::sensor
