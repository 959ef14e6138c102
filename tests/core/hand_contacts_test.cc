#include "core/hand_contacts.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/grasp_synthesizer.h"
#include "core/primitive_shapes.h"
#include "core/units.h"

namespace pbd {
namespace {

// A flat slab (top at z = 2 cm) under the flat, palm-down hand (dorsal +z_W), the hand's lowest
// point 2 mm above it.
struct SlabScene {
  HandModel model = HandModel::Make({});
  CollisionObject slab = CollisionObject::Make(MakeBox(0.30, 0.30, 0.02), "slab");
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  double palm_gap = 0;  // palm's effective point above the slab (m)
  SlabScene() {
    const HandPose pose = model.CalcForwardKinematics(HandJoints::Zero());
    double low = pose.p_HP.z();
    for (const PosedSegment& s : pose.segments) low = std::min({low, s.p_HA.z() - s.radius, s.p_HB.z() - s.radius});
    for (const PalmPiece& piece : model.palm())
      for (const Eigen::Vector3d& v : piece.p_HV) low = std::min(low, v.z());
    X_WH.translation() = Eigen::Vector3d(-pose.p_HP.x(), -pose.p_HP.y(), 0.022 - low);
    palm_gap = pose.p_HP.z() - low + 0.002;
  }
};

TEST(HandContactsTest, FlatHandOnSlabTouchesWithPalmAndFingersAlongUpNormal) {
  SlabScene s;
  const HandContacts c = CalcHandContacts(s.model, HandJoints::Zero(), s.X_WH, s.slab, s.X_WO);
  ASSERT_EQ(c.parts.size(), static_cast<size_t>(kNumHandParts));
  EXPECT_FALSE(c.penetrating);
  ASSERT_FALSE(c.contacts.empty());
  EXPECT_EQ(c.contacts[0].finger, 0);
  // The palm's contact: the slab point under its effective point, normal +z.
  const Eigen::Vector3d p_WP = s.X_WH * s.model.CalcForwardKinematics(HandJoints::Zero()).p_HP;
  EXPECT_NEAR(c.contacts[0].p_WQ.z(), 0.02, 1e-9);
  EXPECT_NEAR(c.contacts[0].p_WQ.x(), p_WP.x(), 1e-9);
  EXPECT_NEAR(c.contacts[0].p_WQ.y(), p_WP.y(), 1e-9);
  for (const ContactPoint& k : c.contacts) {
    EXPECT_NEAR(k.n_W.z(), 1.0, 1e-9);
    EXPECT_FALSE(k.f_W.has_value());
  }
  // Every part's distance agrees with the geometry: surface above z = 2 cm.
  const HandPose pose = s.model.CalcForwardKinematics(HandJoints::Zero());
  for (int i = 0; i < kNumSegments; ++i) {
    const PosedSegment& seg = pose.segments[i];
    const double low = std::min((s.X_WH * seg.p_HA).z(), (s.X_WH * seg.p_HB).z()) - seg.radius;
    // Exact within tolerance; beyond it a cheap lower bound (the object's box) may stand in.
    if (low - 0.02 <= 0.01) {
      EXPECT_NEAR(c.parts[i + 1].distance, low - 0.02, 1e-6) << i;
    } else {
      EXPECT_LE(c.parts[i + 1].distance, low - 0.02 + 1e-6) << i;
    }
    EXPECT_EQ(c.parts[i + 1].touching, low - 0.02 <= 0.01) << i;
  }
  // Sorted by (finger, segment).
  for (size_t k = 1; k < c.contacts.size(); ++k) {
    EXPECT_LT(c.contacts[k - 1].finger * 3 + c.contacts[k - 1].segment, c.contacts[k].finger * 3 + c.contacts[k].segment);
  }
}

TEST(HandContactsTest, ToleranceDecidesTouching) {
  SlabScene s;
  HandContactParams tight;
  tight.tolerance = 0.001;
  // The hand's lowest point is 2 mm above the slab: nothing within 1 mm.
  const HandContacts c = CalcHandContacts(s.model, HandJoints::Zero(), s.X_WH, s.slab, s.X_WO, tight);
  EXPECT_TRUE(c.contacts.empty());
  double nearest = 1;
  for (const HandPartProximity& p : c.parts) nearest = std::min(nearest, p.distance);
  EXPECT_NEAR(nearest, 0.002, 1e-6);
}

TEST(HandContactsTest, MeasuredForcesAreSplitOverTheFingersContactsAlongTheInwardNormal) {
  SlabScene s;
  HandContactParams p;
  p.finger_forces = std::array<double, kNumContactFingers>{2.0, 3.0, 3.0, 3.0, 3.0, 3.0};
  const HandContacts c = CalcHandContacts(s.model, HandJoints::Zero(), s.X_WH, s.slab, s.X_WO, p);
  std::array<int, kNumContactFingers> count{};
  for (const ContactPoint& k : c.contacts) ++count[k.finger];
  for (const ContactPoint& k : c.contacts) {
    ASSERT_TRUE(k.f_W.has_value());
    EXPECT_NEAR(k.f_W->z(), -(*p.finger_forces)[k.finger] / count[k.finger], 1e-12);
  }
}

TEST(HandContactsTest, ThumbAbductionIsTheMetacarpalElevationOutOfThePalmPlane) {
  for (Handedness h : {Handedness::kRight, Handedness::kLeft}) {
    HandModelParams mp;
    mp.handedness = h;
    const HandModel model = HandModel::Make(mp);
    for (double flex : {-10.0, 0.0, 30.0}) {
      for (double abd : {0.0, 20.0, 45.0, 65.0}) {
        HandJoints q = HandJoints::Zero();
        q[kThumbCmcFlex] = DegToRad(flex);
        q[kThumbCmcAbd] = DegToRad(abd);
        q[kThumbMcp] = DegToRad(30);  // distal joints do not change it
        EXPECT_NEAR(CalcThumbAbduction(model, q), DegToRad(abd), 1e-12);
      }
    }
  }
}

TEST(HandContactsTest, ThePalmPiecesOrderChangesNothingButThePalmsDistance) {
  // palm_smallest_first: the same touching parts, contacts and interpenetration; only the palm's
  // distance when it touches may be another piece's — still within the tolerance.
  const HandModel model = HandModel::Make({});
  int palm_touching = 0;
  for (SyntheticGraspKind kind : AllSyntheticGraspKinds()) {
    const SyntheticGrasp g = MakeSyntheticGrasp(model, kind);
    const CollisionObject object = CollisionObject::Make(g.mesh, "object");
    for (double push : {0.0, 0.004, 0.008}) {  // pushed volar, nearer than the grasp: some pieces penetrate
      Eigen::Isometry3d X_WH = g.X_WH;
      X_WH.translation() += X_WH.linear() * Eigen::Vector3d(0, 0, -push);
      HandContactParams fast;
      fast.palm_smallest_first = true;
      const HandContacts a = CalcHandContacts(model, g.q, X_WH, object, g.X_WO);
      const HandContacts b = CalcHandContacts(model, g.q, X_WH, object, g.X_WO, fast);
      ASSERT_EQ(a.contacts.size(), b.contacts.size()) << SyntheticGraspKindName(kind);
      for (size_t i = 0; i < a.contacts.size(); ++i) {
        EXPECT_EQ(a.contacts[i].finger, b.contacts[i].finger);
        EXPECT_EQ(a.contacts[i].segment, b.contacts[i].segment);
        EXPECT_EQ(a.contacts[i].p_WQ, b.contacts[i].p_WQ);
        EXPECT_EQ(a.contacts[i].n_W, b.contacts[i].n_W);
      }
      EXPECT_EQ(a.penetrating, b.penetrating) << SyntheticGraspKindName(kind);
      for (int k = 1; k < kNumHandParts; ++k) EXPECT_EQ(a.parts[k].distance, b.parts[k].distance);
      EXPECT_EQ(a.parts[0].touching, b.parts[0].touching) << SyntheticGraspKindName(kind);
      EXPECT_EQ(a.parts[0].penetrating, b.parts[0].penetrating) << SyntheticGraspKindName(kind);
      if (a.parts[0].touching) {
        ++palm_touching;
        EXPECT_LE(b.parts[0].distance, 0.01);
      } else {
        EXPECT_EQ(a.parts[0].distance, b.parts[0].distance);
      }
    }
  }
  EXPECT_GE(palm_touching, 8);  // the power grasps at least
}

TEST(HandContactsTest, BadInputThrowsOneLineInputErrors) {
  SlabScene s;
  HandJoints q = HandJoints::Zero();
  q[kIndexPip] = std::numeric_limits<double>::quiet_NaN();
  try {
    CalcHandContacts(s.model, q, s.X_WH, s.slab, s.X_WO);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "hand contacts: joint 'index_pip': expected a finite angle, got nan");
  }
  Eigen::Isometry3d sheared = s.X_WH;
  sheared.linear()(0, 1) = 0.1;
  try {
    CalcHandContacts(s.model, HandJoints::Zero(), sheared, s.slab, s.X_WO);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::StartsWith("hand contacts: X_WH: expected a rigid transform"));
  }
  Eigen::Isometry3d mirrored = s.X_WO;
  mirrored.linear()(2, 2) = -1;
  EXPECT_THROW(CalcHandContacts(s.model, HandJoints::Zero(), s.X_WH, s.slab, mirrored), InputError);
  HandContactParams p;
  p.tolerance = 0;
  EXPECT_THROW(CalcHandContacts(s.model, HandJoints::Zero(), s.X_WH, s.slab, s.X_WO, p), InputError);
  HandContactParams f;
  f.finger_forces = std::array<double, kNumContactFingers>{1, 1, -1, 1, 1, 1};
  EXPECT_THROW(CalcHandContacts(s.model, HandJoints::Zero(), s.X_WH, s.slab, s.X_WO, f), InputError);
}

TEST(HandContactsTest, PartsWithAClearLineToTheObjectAreNotHandOnHand) {
  // Kang §5.7.1: a part within tolerance whose line to the object passes through another digit is
  // discarded. Thumb tip held 1.5 cm above the slab with the index's distal segment between them.
  const HandModel model = HandModel::Make({});
  HandJoints q = HandJoints::Zero();
  const HandPose pose = model.CalcForwardKinematics(q);
  const PosedSegment& index_distal = pose.segments[5];
  // A slab whose top is 1 mm below the index distal segment; the hand palm-down.
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  const double top = (index_distal.p_HA.z() - index_distal.radius) - 0.001;
  const CollisionObject slab = CollisionObject::Make(MakeBox(0.4, 0.4, 0.01), "slab");
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = Eigen::Vector3d(0, 0, top - 0.01);
  const HandContacts c = CalcHandContacts(model, q, X_WH, slab, X_WO);
  EXPECT_TRUE(c.parts[1 + 5].touching);
  // Every thumb part within tolerance has a clear line to the slab here (nothing under it).
  for (int s = 0; s < 3; ++s) EXPECT_FALSE(c.parts[1 + s].on_hand) << s;
}


TEST(HandContactsTest, TheSegmentBehindAFingertipTouchingEndOnIsNoContact) {
  // The index pointing straight down (MCP 90°, PIP and DIP straight) at a slab, its tip 1 mm
  // above it: the middle phalanx comes within a 1.5 cm tolerance only at its distal joint, behind
  // the tip, and makes no contact of its own; the tip does.
  const HandModel model = HandModel::Make({});
  HandJoints q = HandJoints::Zero();
  q[kIndexMcp] = DegToRad(90);
  const HandPose pose = model.CalcForwardKinematics(q);
  const PosedSegment& middle = pose.segments[4];
  const PosedSegment& distal = pose.segments[5];
  const double tip_low = std::min(distal.p_HA.z(), distal.p_HB.z()) - distal.radius;
  const CollisionObject slab = CollisionObject::Make(MakeBox(0.4, 0.4, 0.01), "slab");
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = Eigen::Vector3d(distal.p_HB.x(), distal.p_HB.y(), tip_low - 0.001 - 0.01);  // top 1 mm under the tip
  HandContactParams params;
  params.tolerance = 0.015;
  const HandContacts c = CalcHandContacts(model, q, Eigen::Isometry3d::Identity(), slab, X_WO, params);
  const HandPartProximity& m = c.parts[1 + 4];
  const HandPartProximity& d = c.parts[1 + 5];
  EXPECT_NEAR(d.distance, 0.001, 1e-6);
  EXPECT_TRUE(d.touching);
  // The middle's lowest point: its distal joint less its radius.
  EXPECT_NEAR(m.distance, middle.p_HB.z() - middle.radius - (tip_low - 0.001), 1e-6);
  EXPECT_LT(m.distance, params.tolerance);
  EXPECT_TRUE(m.behind_tip);
  EXPECT_FALSE(m.touching);
  int index_contacts = 0;
  for (const ContactPoint& k : c.contacts) index_contacts += k.finger == 2;
  EXPECT_EQ(index_contacts, 1);
  // Lying along an object (the flat hand on the slab, above) the middle phalanx's nearest approach
  // is along its length: a contact. Tilted tip down by 6°, the straight finger's middle phalanx
  // meets the slab at its distal joint, behind the nearer tip — but within 1 mm, where it touches
  // by any measure (kTouchingDistance): a contact all the same.
  const HandJoints flat = HandJoints::Zero();
  const HandPose flat_pose = model.CalcForwardKinematics(flat);
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  X_WH.linear() = Eigen::AngleAxisd(DegToRad(6), Eigen::Vector3d::UnitY()).toRotationMatrix();
  const PosedSegment& flat_distal = flat_pose.segments[5];
  const Eigen::Vector3d tip_W = X_WH * flat_distal.p_HB;
  X_WO.translation() = Eigen::Vector3d(tip_W.x(), tip_W.y(), tip_W.z() - flat_distal.radius - 0.0002 - 0.01);
  const HandContacts tilted = CalcHandContacts(model, flat, X_WH, slab, X_WO);
  const HandPartProximity& tm = tilted.parts[1 + 4];
  EXPECT_LT(tilted.parts[1 + 5].distance, tm.distance);
  EXPECT_LT(tm.distance, kTouchingDistance);
  EXPECT_TRUE(tm.behind_tip);
  EXPECT_TRUE(tm.touching);
}

// The synthetic fingertip grasps touch end-on: their middle phalanges stand within the 1 cm
// tolerance behind the tips (core/grasp_synthesizer.h), so the contact web counts one contact per
// finger.
TEST(HandContactsTest, TheSyntheticFingertipGraspsHaveOneContactPerFinger) {
  const HandModel model = HandModel::Make({});
  for (SyntheticGraspKind kind : {SyntheticGraspKind::kTripod, SyntheticGraspKind::kPrismaticPrecision}) {
    const SyntheticGrasp g = MakeSyntheticGrasp(model, kind);
    const CollisionObject obj = CollisionObject::Make(g.mesh, "object");
    const HandContacts c = CalcHandContacts(model, g.q, g.X_WH, obj, g.X_WO);
    int behind = 0;
    for (const HandPartProximity& p : c.parts) {
      if (p.behind_tip && p.distance <= 0.01) ++behind;
      if (p.touching) {
        EXPECT_EQ(p.segment, 2) << SyntheticGraspKindName(kind) << " finger " << p.finger;
      }
    }
    EXPECT_EQ(c.contacts.size(), kind == SyntheticGraspKind::kTripod ? 3u : 5u) << SyntheticGraspKindName(kind);
    EXPECT_GE(behind, 1) << SyntheticGraspKindName(kind);
  }
}

}  // namespace
}  // namespace pbd
