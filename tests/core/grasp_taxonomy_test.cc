// Kang §5.4.2, §5.7.2, Figs. 22-24, 30-32: the discrimination functions τ_i with μ, σ from Tables 9,
// 10 and 12, the §5.8.3 Gauss values, thumb abduction, the prismatic / disc fits and the labels.
#include "core/grasp_taxonomy.h"

#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/units.h"

#include "tests/core/contact_support.h"

namespace pbd {
namespace {

double Mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); }
double StdDev(const std::vector<double>& v, bool sample) {
  const double m = Mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / (v.size() - (sample ? 1 : 0)));
}
double Round(double x, double step) { return std::round(x / step) * step; }

// Kang Tables 9-12 (C_eff,max per subject), row by row.
const std::vector<double> kTable9 = {0.542, 0.531, 0.522, 0.534, 0.531, 0.526, 0.543, 0.534, 0.505,
                                     0.541, 0.533, 0.535, 0.536, 0.531, 0.529, 0.543, 0.538, 0.528,
                                     0.542, 0.524, 0.522, 0.544, 0.535, 0.453, 0.543, 0.534, 0.532,
                                     0.544, 0.511, 0.515, 0.537, 0.535, 0.513, 0.545, 0.516, 0.497};
const std::vector<double> kTable10 = {0.666, 0.650, 0.681, 0.665, 0.676, 0.661, 0.677, 0.640,
                                      0.672, 0.672, 0.680, 0.645, 0.681, 0.661, 0.678, 0.657,
                                      0.659, 0.683, 0.671, 0.683, 0.683, 0.676, 0.646, 0.627};
const std::vector<double> kTable11 = {0.538, 0.537, 0.538, 0.538, 0.537, 0.540, 0.535, 0.543,
                                      0.535, 0.535, 0.536, 0.536, 0.539, 0.540, 0.537, 0.538,
                                      0.534, 0.524, 0.538, 0.538, 0.539, 0.534, 0.537, 0.528};
const std::vector<double> kTable12 = {0.407, 0.400, 0.375, 0.343, 0.361, 0.447,
                                      0.326, 0.444, 0.493, 0.488, 0.393, 0.426};

TEST(GraspTaxonomyTest, CategoryConstantsAreTheTablesSummaries) {
  // The constants are the thesis's printed summaries; the tables reproduce them to the printed
  // digits — with the population σ for Tables 9, 11, 12 and the sample σ for Table 10 (the thesis
  // is not consistent; docs/grasp-recognition.md).
  const auto& cat = VolarCategories();
  EXPECT_NEAR(Round(Mean(kTable9), 0.001), cat[0].mu, 1e-12);           // 0.528
  EXPECT_NEAR(Round(StdDev(kTable9, false), 0.001), cat[0].sigma, 1e-12);  // 0.017
  EXPECT_NEAR(Round(Mean(kTable10), 0.001), cat[1].mu, 1e-12);          // 0.666
  EXPECT_NEAR(Round(StdDev(kTable10, true), 0.001), cat[1].sigma, 1e-12);  // 0.016
  EXPECT_NEAR(Round(Mean(kTable12), 0.001), cat[2].mu, 1e-12);          // 0.409
  EXPECT_NEAR(Round(StdDev(kTable12, false), 0.001), cat[2].sigma, 1e-12);  // 0.051
  // Table 11 (elliptical cylinders, "mean 0.536, σ 3.8e-3") is no separate category: its mean lies
  // within half a Table 9 σ of Table 9's.
  EXPECT_NEAR(Round(Mean(kTable11), 0.001), 0.536, 1e-12);
  EXPECT_NEAR(Round(StdDev(kTable11, false), 0.0001), 0.0038, 1e-12);
  EXPECT_LT(std::abs(Mean(kTable11) - cat[0].mu), 0.5 * cat[0].sigma);
}

TEST(GraspTaxonomyTest, GaussValuesOfSection583) {
  // Kang §5.8.3: "Effective cohesive index = 0.535347" -> "Gauss values = 0.910846, 0.000000,
  // 0.046480". C_eff is printed to 6 decimals (±5e-7) and dτ/dx ≈ -23 at x there, so τ_0 is
  // determined to ±1.2e-5: the 6e-6 difference is the rounding of the printed C_eff.
  const double x = 0.535347;
  const auto& cat = VolarCategories();
  EXPECT_NEAR(CalcDiscrimination(x, cat[0].mu, cat[0].sigma), 0.910846, 1.2e-5);
  EXPECT_NEAR(CalcDiscrimination(x, cat[1].mu, cat[1].sigma), 0.000000, 5e-7);
  EXPECT_NEAR(CalcDiscrimination(x, cat[2].mu, cat[2].sigma), 0.046480, 1e-6);
  EXPECT_EQ(CalcDiscrimination(0.4, 0.4, 0.1), 1.0);
  EXPECT_NEAR(CalcDiscrimination(0.5, 0.4, 0.1), std::exp(-0.5), 1e-15);
}

TEST(GraspTaxonomyTest, TwoLineFit) {
  // Thumb alone on one line; four fingers at y = +d, -d, -d, +d along x (no x-y correlation, so the
  // best common direction is x): residual 4 d², RMS = d·2/√5.
  const double d = 0.001;
  const std::vector<Eigen::Vector3d> thumb = {Eigen::Vector3d(0.015, -0.03, 0)};
  const std::vector<Eigen::Vector3d> fingers = {Eigen::Vector3d(0.00, d, 0), Eigen::Vector3d(0.01, -d, 0),
                                                Eigen::Vector3d(0.02, -d, 0), Eigen::Vector3d(0.03, d, 0)};
  EXPECT_NEAR(CalcTwoLineFitRms(thumb, fingers), d * 2.0 / std::sqrt(5.0), 1e-12);
  EXPECT_NEAR(CalcTwoLineFitRms({}, {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1)}), 0.0, 1e-12);
  EXPECT_EQ(CalcTwoLineFitRms({}, {}), 0.0);
}

TEST(GraspTaxonomyTest, CircleFit) {
  // Radii r+d, r-d, r+d, r-d at 90° steps: by symmetry the circle of radius r fits, RMS d.
  const double r = 0.029, d = 0.0005;
  std::vector<Eigen::Vector3d> p;
  for (int k = 0; k < 4; ++k) {
    const double rad = r + (k % 2 == 0 ? d : -d), a = k * kPi / 2 + 0.3;
    p.push_back(Eigen::Vector3d(0.1 + rad * std::cos(a), -0.2 + rad * std::sin(a), 0.05));
  }
  EXPECT_NEAR(CalcCircleFitRms(p), d, 1e-9);
  // Exact circle, tilted plane, 5 points: 0.
  std::vector<Eigen::Vector3d> q;
  const Eigen::Vector3d u = Eigen::Vector3d(1, 1, 0).normalized(), v = Eigen::Vector3d(0, 0, 1);
  for (int k = 0; k < 5; ++k) q.push_back(0.02 * (std::cos(1.1 * k) * u + std::sin(1.1 * k) * v));
  EXPECT_NEAR(CalcCircleFitRms(q), 0.0, 1e-12);
  EXPECT_TRUE(std::isinf(CalcCircleFitRms({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(2, 0, 0)})));
  EXPECT_EQ(CalcCircleFitRms({Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0)}), 0.0);
}

using testing::MakeContact;

GraspClassification Classify(const std::vector<ContactPoint>& c, std::optional<double> abduction = std::nullopt,
                             GraspClassificationParams params = {}) {
  const ContactWeb web = MakeContactWeb(c);
  return ClassifyGrasp(web, CalcVirtualFingerMapping(web), abduction, params);
}

TEST(GraspTaxonomyTest, FingertipPrismaticAndDisc) {
  // Five fingertips, thumb opposite four collinear fingers: N0 = N1 = 5, "FIVE-FINGERED PRISMATIC".
  std::vector<ContactPoint> prism = {MakeContact(1, 2, Eigen::Vector3d(0.015, -0.015, 0), Eigen::Vector3d(0, -1, 0))};
  for (int f = 2; f <= 5; ++f) prism.push_back(MakeContact(f, 2, Eigen::Vector3d(0.01 * (f - 2), 0.015, 0), Eigen::Vector3d(0, 1, 0)));
  const GraspClassification p = Classify(prism);
  EXPECT_TRUE(p.fingertip);
  EXPECT_FALSE(p.power);
  EXPECT_EQ(p.label.type, GraspType::kPrismaticPrecision);
  EXPECT_EQ(GraspLabelName(p.label), "FIVE-FINGERED PRISMATIC GRASP");
  EXPECT_NEAR(p.prismatic_fit_rms, 0.0, 1e-12);
  EXPECT_GT(p.disc_fit_rms, 0.001);
  // Four fingertips on a circle (Kang §8.5 first grasp: "FOUR-FINGERED DISC GRASP").
  std::vector<ContactPoint> disc;
  const double angles[] = {270, 30, 90, 150};
  for (int f = 1; f <= 4; ++f) {
    const double a = DegToRad(angles[f - 1]);
    disc.push_back(MakeContact(f, 2, 0.029 * Eigen::Vector3d(std::cos(a), std::sin(a), 0), Eigen::Vector3d(std::cos(a), std::sin(a), 0)));
  }
  const GraspClassification d = Classify(disc);
  EXPECT_EQ(GraspLabelName(d.label), "FOUR-FINGERED DISC GRASP");
  EXPECT_NEAR(d.disc_fit_rms, 0.0, 1e-12);
  EXPECT_GT(d.prismatic_fit_rms, 0.001);
  // Thumb + two fingertips: tripod (Kang §5.8.1 Example 3).
  disc.pop_back();
  EXPECT_EQ(Classify(disc).label.type, GraspType::kTripod);
}

TEST(GraspTaxonomyTest, CompositeNonVolar) {
  // Thumb tip against the index's middle and distal segments: N0 = 2 < N1 = 3, lateral pinch, power.
  const std::vector<ContactPoint> key = {MakeContact(1, 2, Eigen::Vector3d(0, 0, -0.0015), Eigen::Vector3d(0, 0, -1)),
                                         MakeContact(2, 1, Eigen::Vector3d(-0.008, 0, 0.0015), Eigen::Vector3d(0, 0, 1)),
                                         MakeContact(2, 2, Eigen::Vector3d(0.009, 0, 0.0015), Eigen::Vector3d(0, 0, 1))};
  const GraspClassification g = Classify(key);
  EXPECT_FALSE(g.fingertip);
  EXPECT_EQ(g.label.type, GraspType::kLateralPinch);
  EXPECT_TRUE(g.power);
  // Add the middle finger: a pinch grasp (Kang §6: "prismatic pinch grasp").
  std::vector<ContactPoint> pinch = key;
  pinch.push_back(MakeContact(3, 2, Eigen::Vector3d(0.026, 0, 0.0015), Eigen::Vector3d(0, 0, 1)));
  const GraspClassification q = Classify(pinch);
  EXPECT_EQ(q.label.type, GraspType::kPrismaticPinch);
  EXPECT_FALSE(q.power);
}

// A volar web (palm, thumb, two fingers) with its mapping's best C_eff set to `x`: the volar
// classification depends on the contact web only through C_eff,max (Kang §5.7.2).
GraspClassification ClassifyVolar(double x, std::optional<double> abduction = std::nullopt,
                                  GraspClassificationParams params = {}) {
  const ContactWeb web = MakeContactWeb({MakeContact(0, 0, Eigen::Vector3d(0, -0.03, 0), Eigen::Vector3d(0, -1, 0)),
                                         MakeContact(1, 2, Eigen::Vector3d(0.03, 0, 0), Eigen::Vector3d(1, 0, 0)),
                                         MakeContact(2, 2, Eigen::Vector3d(-0.02, 0.02, 0.01), Eigen::Vector3d(-1, 1, 0)),
                                         MakeContact(3, 2, Eigen::Vector3d(-0.02, 0.02, -0.01), Eigen::Vector3d(-1, 1, 0))});
  VirtualFingerMapping mapping = CalcVirtualFingerMapping(web);
  mapping.best.c_eff = x;
  return ClassifyGrasp(web, mapping, abduction, params);
}

TEST(GraspTaxonomyTest, VolarCategoriesAndThumbAbduction) {
  // §5.8.3: C_eff 0.535347 with thumb abduction 32° -> "TYPE 2 'COAL-HAMMER' CYLINDRICAL GRASP".
  const GraspClassification g = ClassifyVolar(0.535347, DegToRad(32.0));
  EXPECT_TRUE(g.volar);
  EXPECT_TRUE(g.power);
  EXPECT_NEAR(g.gauss_values[0], 0.910846, 1.2e-5);
  EXPECT_NEAR(g.gauss_values[2], 0.046480, 1e-6);
  EXPECT_EQ(GraspLabelName(g.label), "TYPE 2 'COAL-HAMMER' CYLINDRICAL GRASP");
  // The same at §5.7.2's 45°: cylindrical. §5.7.3 Ex. 2 (0.508, 23°) and Ex. 3 (0.527, 77°).
  GraspClassificationParams at45;
  at45.thumb_abduction_threshold = DegToRad(45.0);
  EXPECT_EQ(ClassifyVolar(0.535347, DegToRad(32.0), at45).label.type, GraspType::kCylindricalPower);
  EXPECT_EQ(ClassifyVolar(0.508, DegToRad(23.0), at45).label.type, GraspType::kCylindricalPower);
  EXPECT_EQ(ClassifyVolar(0.527, DegToRad(77.0)).label.type, GraspType::kCoalHammerType2);
  EXPECT_EQ(ClassifyVolar(0.527, DegToRad(19.0)).label.type, GraspType::kCylindricalPower);
  // No abduction given: cylindrical, with a warning.
  const GraspClassification none = ClassifyVolar(0.528);
  EXPECT_EQ(none.label.type, GraspType::kCylindricalPower);
  ASSERT_EQ(none.warnings.size(), 1u);
  // §5.7.3 Ex. 1: C_eff 0.356 -> spherical power grasp; Table 12's mean 0.409 too.
  EXPECT_EQ(ClassifyVolar(0.356).label.type, GraspType::kSphericalPower);
  EXPECT_EQ(ClassifyVolar(0.409).label.type, GraspType::kSphericalPower);
  // Table 10's mean: type 1 coal-hammer; this web's thumb touches, which type 1 excludes: warned.
  const GraspClassification t1 = ClassifyVolar(0.666);
  EXPECT_EQ(GraspLabelName(t1.label), "TYPE 1 'COAL-HAMMER' CYLINDRICAL GRASP");
  EXPECT_EQ(t1.warnings.size(), 1u);
  // The documented conflict: §5.7.3 Ex. 2 (23°, printed as cylindrical) is type 2 at the default 20°.
  EXPECT_EQ(ClassifyVolar(0.508, DegToRad(23.0)).label.type, GraspType::kCoalHammerType2);
}

TEST(GraspTaxonomyTest, VolarCategoryByLargestTau) {
  // Every Table 9, 10 and 12 entry falls in its own category by the largest τ, except two Table 9
  // outliers (the thesis does not classify its table entries; this counts what its rule gives).
  const auto& cat = VolarCategories();
  const auto argmax = [&](double x) {
    int best = 0;
    for (int i = 1; i < 3; ++i)
      if (CalcDiscrimination(x, cat[i].mu, cat[i].sigma) > CalcDiscrimination(x, cat[best].mu, cat[best].sigma)) best = i;
    return best;
  };
  int wrong9 = 0, wrong10 = 0, wrong12 = 0;
  for (double x : kTable9) wrong9 += argmax(x) != 0;
  for (double x : kTable10) wrong10 += argmax(x) != 1;
  for (double x : kTable12) wrong12 += argmax(x) != 2;
  EXPECT_EQ(wrong9, 2);  // 0.453 and 0.497 (subjects 7, 11, thin cylinder) score higher as spherical
  EXPECT_EQ(wrong10, 0);
  EXPECT_EQ(wrong12, 0);  // even 0.493 (subject 8): τ_spherical 0.26 > τ_cylindrical 0.12
}

TEST(GraspTaxonomyTest, LabelEnumerationRoundTrips) {
  EXPECT_EQ(AllGraspTypes().size(), 10u);
  // Without a finger count (an operator's label on a subtask with no recognised grasp) the
  // N-fingered precision labels read as §6.3.3 names them.
  EXPECT_EQ(GraspLabelName({GraspType::kPrismaticPrecision, 0}), "PRISMATIC PRECISION GRASP");
  EXPECT_EQ(GraspLabelName({GraspType::kDiscPrecision, 0}), "DISC PRECISION GRASP");
  EXPECT_EQ(GraspLabelName({GraspType::kDiscPrecision, 3}), "THREE-FINGERED DISC GRASP");
  for (GraspType t : AllGraspTypes()) EXPECT_EQ(ParseGraspType(GraspTypeId(t), "s.json"), t);
  try {
    ParseGraspType("power", "s.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "s.json: grasp label 'power': expected one of cylindrical_power, coal_hammer_type1, "
                 "coal_hammer_type2, spherical_power, lateral_pinch, prismatic_pinch, disc_pinch, "
                 "prismatic_precision, disc_precision, tripod");
  }
}

}  // namespace
}  // namespace pbd
