#include "core/motion_profiles.h"

#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

#include "core/demo_synthesizer.h"
#include "core/error.h"
#include "core/units.h"

namespace pbd {
namespace {

using Tips = std::array<Eigen::Vector3d, kNumDigits>;

// Regular pentagon of circumradius r in the z = 0 plane, P1 (thumb) on +x, counter-clockwise.
Tips Pentagon(double r) {
  Tips p;
  for (int i = 0; i < kNumDigits; ++i) {
    const double a = 2.0 * kPi * i / 5.0;
    p[static_cast<size_t>(i)] = Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0);
  }
  return p;
}

TEST(MotionProfilesTest, HeronAreaOfKnownTriangles) {
  EXPECT_DOUBLE_EQ(CalcHeronArea(3, 4, 5), 6.0);                       // right triangle: 3·4/2
  EXPECT_NEAR(CalcHeronArea(2, 2, 2), std::sqrt(3.0), 1e-15);          // equilateral: √3/4 · a²
  EXPECT_EQ(CalcHeronArea(1, 2, 3), 0.0);                              // degenerate (collinear)
}

TEST(MotionProfilesTest, SquareFingertipPolygonArea) {
  // A 10 cm square P1 P2 P3 P4 with P5 on the edge P4–P1: triangles 0.005 + 0.005 + 0 m².
  const Tips p = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(0.1, 0.1, 0),
                  Eigen::Vector3d(0, 0.1, 0), Eigen::Vector3d(0, 0.05, 0)};
  const FingertipPolygon poly = CalcFingertipPolygon(p, Eigen::Vector3d(0.05, 0.05, -0.05));
  EXPECT_NEAR(poly.area, 0.01, 1e-15);
  // eq. (4): (4 P1 + P2 + P3 + P4 + P5) / 8 = (0.2, 0.25, 0) / 8.
  EXPECT_NEAR((poly.p_C - Eigen::Vector3d(0.025, 0.03125, 0)).norm(), 0, 1e-15);
}

TEST(MotionProfilesTest, RegularPentagonAreaCentroidNormalAndFrame) {
  const double r = 0.05;
  const Tips p = Pentagon(r);
  const FingertipPolygon poly = CalcFingertipPolygon(p, Eigen::Vector3d(0, 0, -0.04));
  EXPECT_NEAR(poly.area, 2.5 * r * r * std::sin(DegToRad(72)), 1e-15);  // (5/2) r² sin 72°
  // Σ P_i = 0, so C_a = (4 P1 − P1) / 8 = 3/8 P1.
  EXPECT_NEAR((poly.p_C - Eigen::Vector3d(3.0 / 8.0 * r, 0, 0)).norm(), 0, 1e-15);
  // The hand lies below the plane: the normal points up, away from it.
  EXPECT_NEAR((poly.n - Eigen::Vector3d::UnitZ()).norm(), 0, 1e-12);
  // Frame: x towards the thumb tip (+x), z the normal, y = z × x = +y; origin at C_a.
  EXPECT_NEAR((poly.X_A.linear() - Eigen::Matrix3d::Identity()).norm(), 0, 1e-12);
  EXPECT_NEAR((poly.X_A.translation() - poly.p_C).norm(), 0, 1e-15);
  // With the hand above, the normal flips and the frame stays right-handed.
  const FingertipPolygon flipped = CalcFingertipPolygon(p, Eigen::Vector3d(0, 0, 0.04));
  EXPECT_NEAR((flipped.n + Eigen::Vector3d::UnitZ()).norm(), 0, 1e-12);
  EXPECT_NEAR(flipped.X_A.linear().determinant(), 1.0, 1e-12);
  EXPECT_NEAR((flipped.X_A.linear().col(0) - Eigen::Vector3d::UnitX()).norm(), 0, 1e-12);
}

TEST(MotionProfilesTest, PolygonIsCovariantUnderRigidMotion) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.3, -0.2, 0.9);
  Tips p = Pentagon(0.04);
  p[2].z() = 0.004;  // the tips are no longer coplanar: the best-fit plane must still move with X
  Tips q;
  for (int i = 0; i < kNumDigits; ++i) q[static_cast<size_t>(i)] = X * p[static_cast<size_t>(i)];
  const FingertipPolygon a = CalcFingertipPolygon(p, Eigen::Vector3d(0, 0, -0.05));
  const FingertipPolygon b = CalcFingertipPolygon(q, X * Eigen::Vector3d(0, 0, -0.05));
  EXPECT_NEAR(a.area, b.area, 1e-15);
  EXPECT_NEAR((X * a.p_C - b.p_C).norm(), 0, 1e-14);
  EXPECT_NEAR((X.linear() * a.n - b.n).norm(), 0, 1e-12);
  EXPECT_NEAR(((X * a.X_A).matrix() - b.X_A.matrix()).norm(), 0, 1e-12);
}

TEST(MotionProfilesTest, VelocityOnUnevenTimestampsIsExactForQuadratics) {
  // p(t) = (2 t², −t, 0.5) sampled unevenly, with a dropped sample between 0.27 and 0.5 s.
  const std::vector<double> t = {0.0, 0.1, 0.25, 0.27, 0.5, 0.9};
  std::vector<Eigen::Vector3d> p;
  for (double ti : t) p.emplace_back(2 * ti * ti, -ti, 0.5);
  const std::vector<Eigen::Vector3d> v = CalcVelocity(t, p);
  ASSERT_EQ(v.size(), t.size());
  for (size_t i = 1; i + 1 < t.size(); ++i) {
    EXPECT_NEAR(v[i].x(), 4 * t[i], 1e-12) << "sample " << i;
    EXPECT_NEAR(v[i].y(), -1, 1e-12);
    EXPECT_NEAR(v[i].z(), 0, 1e-12);
  }
  // Ends: one-sided differences, (0.02 − 0) / 0.1 and (1.62 − 0.5) / 0.4.
  EXPECT_NEAR(v[0].x(), 0.2, 1e-12);
  EXPECT_NEAR(v[5].x(), 2.8, 1e-12);
  EXPECT_THROW(CalcVelocity({0.0}, {Eigen::Vector3d::Zero()}), InputError);
}

TEST(MotionProfilesTest, WindowedVelocityIsExactForQuadraticsAndMatchesThreePointAtLowRates) {
  // 120 Hz with every 7th sample dropped: the window (±0.1 s) holds ~20 samples and the local
  // quadratic fit is exact for p(t) = (2 t², −t, 3 t² − t); also at the ends (one-sided window).
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 120; ++i) {
    if (i % 7 == 3) continue;
    const double ti = i / 120.0;
    t.push_back(ti);
    p.emplace_back(2 * ti * ti, -ti, 3 * ti * ti - ti);
  }
  const std::vector<Eigen::Vector3d> v = CalcVelocity(t, p, 0.2);
  ASSERT_EQ(v.size(), t.size());
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(v[i].x(), 4 * t[i], 1e-9) << "sample " << i;
    EXPECT_NEAR(v[i].y(), -1, 1e-9);
    EXPECT_NEAR(v[i].z(), 6 * t[i] - 1, 1e-9);
  }
  // At 4.5 Hz no other sample lies within ±0.1 s: identical to the three-point version.
  std::vector<double> t2;
  std::vector<Eigen::Vector3d> p2;
  for (int i = 0; i < 12; ++i) {
    t2.push_back(i / 4.5);
    p2.emplace_back(std::sin(i), std::cos(2.0 * i), 0.1 * i * i * i);
  }
  const std::vector<Eigen::Vector3d> a = CalcVelocity(t2, p2), b = CalcVelocity(t2, p2, 0.2);
  for (size_t i = 0; i < t2.size(); ++i) EXPECT_EQ(a[i], b[i]) << "sample " << i;
}

TEST(MotionProfilesTest, WindowedVelocityNoiseFloorIsRateIndependent) {
  // A still hand with 0.5 mm (1σ per axis) tracker noise: the mean speed of the three-point
  // difference grows with the rate (≈ σ·√2·rate/2·1.6 per axis); the 0.2 s window keeps it within
  // a factor 2 of the 4.5 Hz value at 120 Hz.
  auto mean_speed = [](double rate, double window) {
    std::uint32_t state = 12345;
    auto uniform = [&state]() {
      state = state * 1664525u + 1013904223u;
      return (state >> 8) / 16777216.0;
    };
    std::vector<double> t;
    std::vector<Eigen::Vector3d> p;
    const int n = static_cast<int>(20 * rate);
    for (int i = 0; i < n; ++i) {
      t.push_back(i / rate);
      Eigen::Vector3d e;
      for (int k = 0; k < 3; ++k) {  // Box–Muller
        const double u1 = uniform() + 1e-12, u2 = uniform();
        e[k] = 0.0005 * std::sqrt(-2 * std::log(u1)) * std::cos(2 * kPi * u2);
      }
      p.push_back(e);
    }
    const std::vector<Eigen::Vector3d> v = CalcVelocity(t, p, window);
    double s = 0;
    for (const auto& x : v) s += x.norm();
    return s / static_cast<double>(v.size());
  };
  const double low = mean_speed(4.5, 0.2);
  const double high_3pt = mean_speed(120, 0);
  const double high = mean_speed(120, 0.2);
  EXPECT_GT(high_3pt, 10 * low);
  EXPECT_LT(high, 2 * low);
  EXPECT_GT(high, 0.3 * low);
}

TEST(MotionProfilesTest, NormalizeKeepsRawAndScalesToOne) {
  const std::vector<double> v = {0.5, 2.0, std::nan(""), 1.0};
  const std::vector<double> n = NormalizeToMaxOne(v);
  EXPECT_DOUBLE_EQ(n[0], 0.25);
  EXPECT_DOUBLE_EQ(n[1], 1.0);
  EXPECT_TRUE(std::isnan(n[2]));
  EXPECT_DOUBLE_EQ(n[3], 0.5);
  EXPECT_EQ(NormalizeToMaxOne({0.0, 0.0}), (std::vector<double>{0.0, 0.0}));
}

TEST(MotionProfilesTest, ProfilesOfSynthesizedPickAndPlace) {
  PickAndPlaceParams params;
  params.rate = 30;
  const Demonstration demo = MakePickAndPlaceDemonstration(params);
  const HandModel model = HandModel::Make(demo.hand);
  const MotionProfiles mp = CalcMotionProfiles(demo, model);
  ASSERT_EQ(mp.size(), static_cast<int>(demo.frames.size()));
  double max_vsr = 0;
  for (int i = 0; i < mp.size(); ++i) {
    const Frame& f = demo.frames[static_cast<size_t>(i)];
    const HandPose pose = model.CalcForwardKinematics(f.q);
    std::array<Eigen::Vector3d, kNumDigits> p_HF;
    for (int d = 0; d < kNumDigits; ++d) p_HF[static_cast<size_t>(d)] = pose.p_HF[static_cast<size_t>(d)];
    // The area does not depend on the frame the tips are expressed in.
    EXPECT_NEAR(mp.area[static_cast<size_t>(i)], CalcFingertipPolygon(p_HF, pose.p_HP).area, 1e-12);
    EXPECT_GT(mp.area[static_cast<size_t>(i)], 0);
    EXPECT_DOUBLE_EQ(mp.volume_sweep_rate[static_cast<size_t>(i)],
                     mp.area[static_cast<size_t>(i)] * mp.speed[static_cast<size_t>(i)]);
    // The normal points away from the hand (the palm contact point).
    EXPECT_GT(mp.n_W[static_cast<size_t>(i)].dot(mp.p_WC[static_cast<size_t>(i)] - f.X_WH * pose.p_HP), 0);
    // Flexion: the mean of the index MCP, PIP, DIP; of all 15 flexion DOF.
    EXPECT_NEAR(mp.flexion_per_digit[static_cast<size_t>(i)][1],
                (f.q[kIndexMcp] + f.q[kIndexPip] + f.q[kIndexDip]) / 3, 1e-15);
    double sum = f.q[kThumbCmcFlex] + f.q[kThumbMcp] + f.q[kThumbIp];
    for (int g = 0; g < 4; ++g) sum += f.q[kIndexMcp + 4 * g] + f.q[kIndexPip + 4 * g] + f.q[kIndexDip + 4 * g];
    EXPECT_NEAR(mp.flexion[static_cast<size_t>(i)], sum / 15, 1e-15);
    EXPECT_NEAR(mp.flexion_reciprocal[static_cast<size_t>(i)] * mp.flexion[static_cast<size_t>(i)], 1, 1e-12);
    max_vsr = std::max(max_vsr, mp.volume_sweep_rate[static_cast<size_t>(i)]);
  }
  // The hand rests during the grasp (1.8–2.3 s): tremor-level speed; it moves fast mid-reach.
  EXPECT_LT(mp.speed[63], 0.05);   // t = 2.1 s
  EXPECT_GT(mp.speed[27], 0.3);    // t = 0.9 s
  // The preshape opens the hand: mid-reach area exceeds the wrapped grasp's (Kang §4.3.1).
  EXPECT_GT(mp.area[48], mp.area[90]);
  double max_norm = 0;
  for (double v : mp.volume_sweep_rate_normalized) max_norm = std::max(max_norm, v);
  EXPECT_DOUBLE_EQ(max_norm, 1.0);
  EXPECT_DOUBLE_EQ(mp.volume_sweep_rate_normalized[10], mp.volume_sweep_rate[10] / max_vsr);
}

TEST(MotionProfilesTest, RejectsBadTimes) {
  PickAndPlaceParams params;
  params.rate = 5;
  Demonstration demo = MakePickAndPlaceDemonstration(params);
  const HandModel model = HandModel::Make(demo.hand);
  demo.frames[3].t = demo.frames[2].t;
  try {
    CalcMotionProfiles(demo, model);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "pick_and_place_cylinder: frame 3: time 0.4 s: expected more than the previous frame's 0.4 s");
  }
  demo.frames.resize(1);
  EXPECT_THROW(CalcMotionProfiles(demo, model), InputError);
  EXPECT_THROW(MakeMotionProfilesFromSeries({0, 1}, {0}, {0, 0}), InputError);
}

}  // namespace
}  // namespace pbd
