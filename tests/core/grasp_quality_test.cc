#include "core/grasp_quality.h"

#include <cmath>
#include <limits>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/units.h"

namespace pbd {
namespace {

// Planar 2-link arm: x = l1 c1 + l2 c12, y = l1 s1 + l2 s12.
Eigen::MatrixXd PlanarJacobian(double l1, double l2, double t1, double t2) {
  Eigen::MatrixXd j(2, 2);
  j << -l1 * std::sin(t1) - l2 * std::sin(t1 + t2), -l2 * std::sin(t1 + t2),
      l1 * std::cos(t1) + l2 * std::cos(t1 + t2), l2 * std::cos(t1 + t2);
  return j;
}

TEST(GraspQualityTest, ManipulabilityOfPlanarTwoLinkArmIsL1L2SinTheta2) {
  const double l1 = 0.3;
  const double l2 = 0.2;
  for (double t2 : {0.3, 1.0, kPi / 2, 2.5, -0.7}) {
    EXPECT_NEAR(CalcManipulability(PlanarJacobian(l1, l2, 0.4, t2)), l1 * l2 * std::abs(std::sin(t2)), 1e-12) << t2;
  }
  EXPECT_NEAR(CalcManipulability(PlanarJacobian(l1, l2, 0.4, 0.0)), 0.0, 1e-12);  // stretched: singular
  EXPECT_EQ(CalcManipulability(Eigen::MatrixXd::Ones(3, 2)), 0.0);                // m > n
}

TEST(GraspQualityTest, CompatibilityIndexOnDiagonalJacobianMatchesHandComputedTerms) {
  const double a = 2.0;
  const double b = 0.5;
  const double c = 3.0;
  const Eigen::MatrixXd j = Eigen::Vector3d(a, b, c).asDiagonal();  // JJᵀ = diag(a², b², c²)
  std::vector<CompatibilityTerm> terms(4);
  terms[0].u = Eigen::Vector3d::UnitX();  // force accuracy: uᵀJJᵀu = a²
  terms[0].weight = 1.0;
  terms[1].u = Eigen::Vector3d::UnitY();  // velocity accuracy: uᵀ(JJᵀ)⁻¹u = 1/b²
  terms[1].weight = 10.0;
  terms[1].velocity = true;
  terms[2].u = Eigen::Vector3d::UnitZ();  // force magnitude: α² = 1/c²
  terms[2].weight = 2.0;
  terms[2].magnitude = true;
  terms[3].u = Eigen::Vector3d::UnitX();  // velocity magnitude: β² = a²
  terms[3].weight = 0.5;
  terms[3].velocity = true;
  terms[3].magnitude = true;
  EXPECT_NEAR(CalcCompatibilityIndex(j, terms), a * a + 10.0 / (b * b) + 2.0 / (c * c) + 0.5 * a * a, 1e-12);
}

TEST(GraspQualityTest, ContactCompatibilityIsThesisInstanceAndRotationInvariant) {
  const Eigen::MatrixXd j = Eigen::Vector3d(2.0, 0.5, 3.0).asDiagonal();
  // Normal z: w_n c² + w_t (1/a² + 1/b²).
  const double expected = 9.0 + 10.0 * (0.25 + 4.0);
  EXPECT_NEAR(CalcContactCompatibilityIndex(j, {Eigen::Vector3d::UnitZ()}), expected, 1e-12);
  // Rotating J and the normal together changes nothing (tangent basis choice included).
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_NEAR(CalcContactCompatibilityIndex(r * j, {r * Eigen::Vector3d::UnitZ()}), expected, 1e-9);
  // A direction the finger cannot move along (pseudo-inverse) contributes nothing.
  const Eigen::MatrixXd singular = Eigen::Vector3d(2.0, 0.0, 3.0).asDiagonal();
  EXPECT_NEAR(CalcContactCompatibilityIndex(singular, {Eigen::Vector3d::UnitZ()}), 9.0 + 10.0 * 0.25, 1e-12);
  // Two contacts, block-diagonal J: the sum of the per-contact values.
  Eigen::MatrixXd two = Eigen::MatrixXd::Zero(6, 6);
  two.topLeftCorner(3, 3) = j;
  two.bottomRightCorner(3, 3) = 2.0 * Eigen::Matrix3d::Identity();
  EXPECT_NEAR(CalcContactCompatibilityIndex(two, {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX()}),
              expected + 4.0 + 10.0 * (0.25 + 0.25), 1e-12);
}

TEST(GraspQualityTest, TangentBasisIsRightHandedAndOrthonormal) {
  for (const Eigen::Vector3d& n : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0.3, -0.4, 0.5)}) {
    const Eigen::Vector3d u = n.normalized();
    Eigen::Vector3d t1;
    Eigen::Vector3d t2;
    CalcTangentBasis(u, &t1, &t2);
    EXPECT_NEAR(t1.norm(), 1.0, 1e-12);
    EXPECT_NEAR(t2.norm(), 1.0, 1e-12);
    EXPECT_NEAR(t1.dot(u), 0.0, 1e-12);
    EXPECT_NEAR((t1.cross(t2) - u).norm(), 0.0, 1e-12);
  }
}

TEST(GraspQualityTest, ContactWrenchesHaveHandComputedValues) {
  WrenchContact contact;
  contact.p_W = Eigen::Vector3d(1, 0, 0);
  contact.n_W = Eigen::Vector3d(1, 0, 0);
  WrenchSpaceParams params;
  params.friction = 0.5;
  params.cone_edges = 4;
  const std::vector<Wrench> w = CalcContactWrenches({contact}, Eigen::Vector3d::Zero(), 2.0, params);
  ASSERT_EQ(w.size(), 4u);
  // t1 = y, t2 = z; edge 0: f = (-1, 0.5, 0), τ = (1,0,0) × f = (0, 0, 0.5), scaled by 1/ρ = 1/2.
  Wrench expected0;
  expected0 << -1, 0.5, 0, 0, 0, 0.25;
  EXPECT_NEAR((w[0] - expected0).norm(), 0.0, 1e-12);
  // Edge 1 (φ = 90°): f = (-1, 0, 0.5), τ = (0, -0.5, 0) / 2.
  Wrench expected1;
  expected1 << -1, 0, 0.5, 0, -0.25, 0;
  EXPECT_NEAR((w[1] - expected1).norm(), 0.0, 1e-12);
  params.friction = 0.0;  // frictionless: one wrench per contact
  EXPECT_EQ(CalcContactWrenches({contact}, Eigen::Vector3d::Zero(), 2.0, params).size(), 1u);
}

TEST(GraspQualityTest, ContactWrenchesRejectBadParameters) {
  WrenchContact contact;
  WrenchSpaceParams params;
  params.friction = -0.1;
  EXPECT_THROW(
      {
        try {
          CalcContactWrenches({contact}, Eigen::Vector3d::Zero(), 1.0, params);
        } catch (const InputError& e) {
          EXPECT_STREQ(e.what(), "grasp quality: friction: expected a finite number >= 0, got -0.1");
          throw;
        }
      },
      InputError);
  params = WrenchSpaceParams();
  params.cone_edges = 2;
  EXPECT_THROW(CalcContactWrenches({contact}, Eigen::Vector3d::Zero(), 1.0, params), InputError);
  EXPECT_THROW(CalcContactWrenches({contact}, Eigen::Vector3d::Zero(), 0.0, {}), InputError);
  contact.n_W = Eigen::Vector3d(0, 0, 2);
  EXPECT_THROW(CalcContactWrenches({contact}, Eigen::Vector3d::Zero(), 1.0, {}), InputError);
}

TEST(GraspQualityTest, EpsilonOfCrossPolytopeAndHypercube) {
  std::vector<Wrench> cross;
  for (int i = 0; i < 6; ++i) {
    cross.push_back(Wrench::Unit(i));
    cross.push_back(-Wrench::Unit(i));
  }
  // The facets of the 6-D cross-polytope are the planes Σ ±x_i = 1: distance 1/√6.
  const WrenchSpaceQuality q = CalcFerrariCannyEpsilon(cross);
  EXPECT_TRUE(q.force_closure);
  EXPECT_NEAR(q.epsilon, 1.0 / std::sqrt(6.0), 1e-9);
  EXPECT_NEAR(q.weakest_direction.norm(), 1.0, 1e-9);
  EXPECT_NEAR(q.weakest_direction.cwiseAbs().minCoeff(), 1.0 / std::sqrt(6.0), 1e-9);
  EXPECT_TRUE(q.note.empty());
  std::vector<Wrench> cube;
  for (int mask = 0; mask < 64; ++mask) {
    Wrench w;
    for (int i = 0; i < 6; ++i) w[i] = (mask >> i) & 1 ? 1.0 : -1.0;
    cube.push_back(w);
  }
  EXPECT_NEAR(CalcFerrariCannyEpsilon(cube).epsilon, 1.0, 1e-9);
  // Shift the cross-polytope off the origin: no force closure.
  for (Wrench& w : cross) w[0] += 2.0;
  const WrenchSpaceQuality shifted = CalcFerrariCannyEpsilon(cross);
  EXPECT_FALSE(shifted.force_closure);
  EXPECT_EQ(shifted.epsilon, 0.0);
  EXPECT_EQ(shifted.note, "origin outside the wrench hull");
}

TEST(GraspQualityTest, DegenerateWrenchSetsGiveZeroWithoutQhullOutput) {
  ::testing::internal::CaptureStderr();
  std::vector<Wrench> flat;  // ±e_1..±e_5: a 5-D set
  for (int i = 0; i < 5; ++i) {
    flat.push_back(Wrench::Unit(i));
    flat.push_back(-Wrench::Unit(i));
  }
  const WrenchSpaceQuality q = CalcFerrariCannyEpsilon(flat);
  EXPECT_EQ(q.epsilon, 0.0);
  EXPECT_FALSE(q.force_closure);
  EXPECT_EQ(q.note, "10 wrenches span 5 of 6 dimensions");
  std::vector<Wrench> six;  // independent but only 6: no interior
  for (int i = 0; i < 6; ++i) six.push_back(Wrench::Unit(i) - 0.1 * Wrench::Ones());
  EXPECT_EQ(CalcFerrariCannyEpsilon(six).note, "6 wrenches cannot enclose the origin in 6 dimensions (need >= 7)");
  EXPECT_EQ(CalcFerrariCannyEpsilon({}).note, "no wrenches");
  // Nearly flat (passes the rank test, Qhull sees a thin hull): ε tiny or a Qhull note, never a print.
  std::vector<Wrench> thin;
  for (int i = 0; i < 6; ++i) {
    const double scale = i == 5 ? 1e-8 : 1.0;
    thin.push_back(scale * Wrench::Unit(i));
    thin.push_back(-scale * Wrench::Unit(i));
  }
  const WrenchSpaceQuality t = CalcFerrariCannyEpsilon(thin);
  EXPECT_LT(t.epsilon, 1e-7);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

// Support function h(d) = max_i w_i·d: the hull contains the ball of radius ε iff h(d) ≥ ε for
// every unit d, and the weakest facet's normal d* has h(d*) = ε.
void ExpectEpsilonIsInscribedRadius(const std::vector<Wrench>& wrenches, const WrenchSpaceQuality& q) {
  ASSERT_TRUE(q.force_closure);
  auto support = [&](const Wrench& d) {
    double h = -1e300;
    for (const Wrench& w : wrenches) h = std::max(h, w.dot(d));
    return h;
  };
  EXPECT_NEAR(support(q.weakest_direction), q.epsilon, 1e-9);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gauss;
  double min_h = 1e300;
  for (int k = 0; k < 20000; ++k) {
    Wrench d;
    for (int i = 0; i < 6; ++i) d[i] = gauss(rng);
    min_h = std::min(min_h, support(d.normalized()));
  }
  EXPECT_GE(min_h, q.epsilon - 1e-9);
}

WrenchContact SphereContact(const Eigen::Vector3d& direction) {
  WrenchContact c;
  c.n_W = direction.normalized();
  c.p_W = c.n_W;  // unit sphere at the origin
  return c;
}

TEST(GraspQualityTest, SixAxisContactsOnUnitSphere) {
  std::vector<WrenchContact> contacts;
  for (int i = 0; i < 3; ++i) {
    contacts.push_back(SphereContact(Eigen::Vector3d::Unit(i)));
    contacts.push_back(SphereContact(-Eigen::Vector3d::Unit(i)));
  }
  WrenchSpaceParams frictionless;
  frictionless.friction = 0.0;
  // Frictionless normals through the centre exert no torque: a 3-D wrench set.
  const WrenchSpaceQuality none = CalcFerrariCannyEpsilon(CalcContactWrenches(contacts, Eigen::Vector3d::Zero(), 1.0, frictionless));
  EXPECT_FALSE(none.force_closure);
  EXPECT_EQ(none.note, "6 wrenches span 3 of 6 dimensions");
  const std::vector<Wrench> w = CalcContactWrenches(contacts, Eigen::Vector3d::Zero(), 1.0, {});
  const WrenchSpaceQuality q = CalcFerrariCannyEpsilon(w);
  ExpectEpsilonIsInscribedRadius(w, q);
  // Analytic: the weakest direction is a pure torque about a cube diagonal, τ̂ = (±1, ±1, ±1)/√3.
  // Contact at s·e_x exerts τ = s μ (e_x × t) = s μ (0, −sin φ, cos φ); with the 8-edge cone's
  // φ = ±45°, h(τ̂) = μ (√2/2)(2/√3) = μ √(2/3) (pure forces and mixed directions support more).
  EXPECT_NEAR(q.epsilon, 0.5 * std::sqrt(2.0 / 3.0), 1e-9);
  EXPECT_NEAR(q.weakest_direction.head<3>().norm(), 0.0, 1e-9);
  EXPECT_NEAR(q.weakest_direction.tail<3>().cwiseAbs().minCoeff(), 1.0 / std::sqrt(3.0), 1e-9);
  // More friction, a larger hull.
  WrenchSpaceParams more;
  more.friction = 1.0;
  EXPECT_GT(CalcFerrariCannyEpsilon(CalcContactWrenches(contacts, Eigen::Vector3d::Zero(), 1.0, more)).epsilon,
            q.epsilon);
}

TEST(GraspQualityTest, ThreeContactsAt120DegreesWithFrictionHaveForceClosure) {
  std::vector<WrenchContact> contacts;
  for (int k = 0; k < 3; ++k) {
    const double a = 2.0 * kPi * k / 3.0;
    contacts.push_back(SphereContact(Eigen::Vector3d(std::cos(a), std::sin(a), 0.0)));
  }
  const std::vector<Wrench> w = CalcContactWrenches(contacts, Eigen::Vector3d::Zero(), 1.0, {});
  const WrenchSpaceQuality q = CalcFerrariCannyEpsilon(w);
  ExpectEpsilonIsInscribedRadius(w, q);
  EXPECT_GT(q.epsilon, 0.0);
  WrenchSpaceParams frictionless;
  frictionless.friction = 0.0;
  EXPECT_FALSE(CalcFerrariCannyEpsilon(CalcContactWrenches(contacts, Eigen::Vector3d::Zero(), 1.0, frictionless)).force_closure);
}

TEST(GraspQualityTest, TwoAntipodalHardFingerContactsCannotResistTorqueAboutTheirAxis) {
  // Point contacts with friction at ±x: every wrench has zero torque about x, so the set spans
  // 5 of 6 dimensions and ε = 0 however large μ is (soft fingers, below, resist it).
  const std::vector<WrenchContact> contacts = {SphereContact(Eigen::Vector3d::UnitX()),
                                               SphereContact(-Eigen::Vector3d::UnitX())};
  WrenchSpaceParams params;
  params.friction = 1.0;
  const std::vector<Wrench> w = CalcContactWrenches(contacts, Eigen::Vector3d::Zero(), 1.0, params);
  for (const Wrench& wrench : w) EXPECT_NEAR(wrench[3], 0.0, 1e-12);
  const WrenchSpaceQuality q = CalcFerrariCannyEpsilon(w);
  EXPECT_FALSE(q.force_closure);
  EXPECT_EQ(q.epsilon, 0.0);
  EXPECT_EQ(q.note, "16 wrenches span 5 of 6 dimensions");
  // A third contact off the axis restores closure, with a small ε.
  std::vector<WrenchContact> three = contacts;
  three.push_back(SphereContact(Eigen::Vector3d(0, 1, 0)));
  const std::vector<Wrench> w3 = CalcContactWrenches(three, Eigen::Vector3d::Zero(), 1.0, params);
  const WrenchSpaceQuality q3 = CalcFerrariCannyEpsilon(w3);
  ExpectEpsilonIsInscribedRadius(w3, q3);
}

TEST(GraspQualityTest, TwoAntipodalSoftFingerContactsHaveForceClosure) {
  // The same pair as soft fingers (γ > 0): the two extreme-torsion wrenches per contact carry a
  // torque ±γ about x, so the set spans 6 dimensions and the origin is inside.
  EXPECT_NEAR(SoftFingerTorsion(0.5, 0.005), 3.0 * kPi / 16.0 * 0.5 * 0.005, 1e-15);  // ≈ 1.47 mm
  const std::vector<WrenchContact> contacts = {SphereContact(Eigen::Vector3d::UnitX()),
                                               SphereContact(-Eigen::Vector3d::UnitX())};
  WrenchSpaceParams params;
  params.friction = 1.0;
  params.torsional_friction = 0.2;
  const std::vector<Wrench> w = CalcContactWrenches(contacts, Eigen::Vector3d::Zero(), 1.0, params);
  ASSERT_EQ(w.size(), 2u * (8u + 2u));
  // Contact at +x: normal force −x with torques ±0.2 about x (ρ = 1), no other moment.
  const Wrench& soft = w[8];
  EXPECT_NEAR((soft.head<3>() - Eigen::Vector3d(-1, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((soft.tail<3>() - Eigen::Vector3d(0.2, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((w[9].tail<3>() - Eigen::Vector3d(-0.2, 0, 0)).norm(), 0.0, 1e-12);
  const WrenchSpaceQuality q = CalcFerrariCannyEpsilon(w);
  EXPECT_TRUE(q.force_closure) << q.note;
  ExpectEpsilonIsInscribedRadius(w, q);
  // ε grows with γ (more torsion to spend) and is capped by the force directions.
  params.torsional_friction = 0.4;
  const WrenchSpaceQuality q2 = CalcFerrariCannyEpsilon(CalcContactWrenches(contacts, Eigen::Vector3d::Zero(), 1.0, params));
  EXPECT_GT(q2.epsilon, q.epsilon);
  params.torsional_friction = -0.1;
  EXPECT_THROW(CalcContactWrenches(contacts, Eigen::Vector3d::Zero(), 1.0, params), InputError);
  params.torsional_friction = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(CalcContactWrenches(contacts, Eigen::Vector3d::Zero(), 1.0, params), InputError);
}

TEST(GraspQualityTest, ContactsAllOnOneSideHaveNoForceClosure) {
  std::vector<WrenchContact> contacts;
  for (const Eigen::Vector3d& d : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.5, 0, 1), Eigen::Vector3d(0, 0.5, 1),
                                   Eigen::Vector3d(-0.5, -0.5, 1)}) {
    contacts.push_back(SphereContact(d));
  }
  const WrenchSpaceQuality q = CalcFerrariCannyEpsilon(CalcContactWrenches(contacts, Eigen::Vector3d::Zero(), 1.0, {}));
  EXPECT_FALSE(q.force_closure);
  EXPECT_EQ(q.epsilon, 0.0);
  EXPECT_EQ(q.note, "origin outside the wrench hull");
}

TEST(GraspQualityTest, ObjectRadiusIsFarthestVertex) {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}};
  mesh.triangles = {{0, 1, 2}};
  EXPECT_NEAR(CalcObjectRadius(mesh, Eigen::Vector3d(0, 0, 0)), 2.0, 1e-12);
  EXPECT_NEAR(CalcObjectRadius(mesh, Eigen::Vector3d(0, 1, 0)), std::sqrt(2.0), 1e-12);
}

}  // namespace
}  // namespace pbd
