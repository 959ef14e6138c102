// The grasp abstraction hierarchy (Kang §5.8, Fig. 40; core/grasp_hierarchy.h): its elements and
// links for the §5.8.3 type 2 coal-hammer power grasp and a synthesised tripod (Fig. 46) posed with
// the hand model.
#include "core/grasp_hierarchy.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/collision.h"
#include "core/error.h"
#include "core/grasp_synthesizer.h"
#include "core/hand_contacts.h"
#include "core/units.h"
#include "tests/core/contact_support.h"

namespace pbd {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::StrEq;
using ::testing::ThrowsMessage;

// A contact on a cylinder of radius 3.3 cm along x: normal (0, sin a, cos a), position x + R·n
// (the geometry of assets/grasps/power_cylinder_thumb_abducted.json).
ContactPoint OnCylinder(int finger, int segment, double x_cm, double a_deg) {
  const double a = DegToRad(a_deg);
  const Eigen::Vector3d n(0, std::sin(a), std::cos(a));
  return testing::MakeContact(finger, segment, Eigen::Vector3d(CmToM(x_cm), 0, 0) + 0.033 * n, n);
}

// Kang §5.8.3 experiment 1: palm, thumb and four wrapped fingers on a cylinder; thumb abducted 32°.
ContactWeb PowerWeb() {
  std::vector<ContactPoint> c{OnCylinder(0, 0, 0.0, -90)};
  const double xs[4] = {2.7, 0.9, -0.9, -2.6};
  for (int f = 2; f <= 5; ++f) {
    c.push_back(OnCylinder(f, 0, xs[f - 2], -42));
    c.push_back(OnCylinder(f, 1, xs[f - 2], 18));
    c.push_back(OnCylinder(f, 2, xs[f - 2], 72));
  }
  c.push_back(OnCylinder(1, 0, 3.6, -138));
  c.push_back(OnCylinder(1, 1, 4.2, 175));
  c.push_back(OnCylinder(1, 2, 4.6, 132));
  return MakeContactWeb(c);
}

struct Analysed {
  ContactWeb web;
  VirtualFingerMapping mapping;
  GraspClassification cls;
  std::vector<OppositionSpace> opp;
};
Analysed Analyse(const ContactWeb& web, std::optional<double> thumb_abduction) {
  Analysed a;
  a.web = web;
  a.mapping = CalcVirtualFingerMapping(web);
  a.cls = ClassifyGrasp(web, a.mapping, thumb_abduction);
  a.opp = CalcOppositionSpaces(web, a.mapping.best);
  return a;
}

TEST(GraspHierarchyTest, PowerGraspOfSection583) {
  const Analysed a = Analyse(PowerWeb(), DegToRad(32.0));
  const GraspHierarchy h = MakeGraspHierarchy(a.web, a.mapping.best, a.cls, a.opp);
  // HAND: the symbol level, as the §5.8.3 HAND schema.
  EXPECT_EQ(h.n_frames, 1);
  EXPECT_TRUE(h.hand.active);
  EXPECT_EQ(h.hand.grasp_name, "TYPE 2 'COAL-HAMMER' CYLINDRICAL GRASP");
  EXPECT_EQ(h.hand.grasp_id, "coal_hammer_type2");
  EXPECT_TRUE(h.hand.power);
  EXPECT_TRUE(h.hand.volar);
  EXPECT_EQ(h.hand.configuration, "{(0)(1)(2345)}");
  EXPECT_DOUBLE_EQ(h.hand.effective_cohesive_index, a.mapping.best.c_eff);
  EXPECT_EQ(h.hand.contact_code, "111111");
  EXPECT_EQ(h.hand.n0, 6);
  EXPECT_EQ(h.hand.n1, 16);
  EXPECT_EQ(h.hand.gauss_values, a.cls.gauss_values);
  // VF0 = {palm} (HAS-MEMBER VOLAR), VF1 = {thumb}, VF2 = four fingers, SPAN 1, 1, 4.
  ASSERT_EQ(h.vfs.size(), 3u);
  EXPECT_THAT(h.vfs[0].fingers, ElementsAre(0));
  EXPECT_THAT(h.vfs[1].fingers, ElementsAre(1));
  EXPECT_THAT(h.vfs[2].fingers, ElementsAre(2, 3, 4, 5));
  EXPECT_EQ(h.vfs[0].span, 1);
  EXPECT_EQ(h.vfs[2].span, 4);
  EXPECT_DOUBLE_EQ(h.vfs[0].cohesive_index, 1.0);
  EXPECT_DOUBLE_EQ(h.vfs[2].cohesive_index, a.mapping.best.vfs[2].cohesive_index);
  // OPP0 = (VF0, VF1), OPP1 = (VF0, VF2), OPP2 = (VF1, VF2); each VF is a member of the two that name it.
  ASSERT_EQ(h.oppositions.size(), 3u);
  EXPECT_EQ(h.oppositions[1].vf_a, 0);
  EXPECT_EQ(h.oppositions[1].vf_b, 2);
  EXPECT_EQ(h.oppositions[0].type, OppositionType::kPalm);
  EXPECT_EQ(h.oppositions[2].type, OppositionType::kPad);
  EXPECT_DOUBLE_EQ(h.oppositions[2].strength, a.opp[2].strength);
  EXPECT_THAT(h.vfs[0].oppositions, ElementsAre(0, 1));
  EXPECT_THAT(h.vfs[1].oppositions, ElementsAre(0, 2));
  EXPECT_THAT(h.vfs[2].oppositions, ElementsAre(1, 2));
  // VOLAR: the palm, in VF0, with its contact and the §5.7.1 unit force against the normal.
  EXPECT_TRUE(h.volar.active);
  EXPECT_EQ(h.volar.vf, 0);
  ASSERT_TRUE(h.volar.p_WQ.has_value());
  EXPECT_TRUE(h.volar.p_WQ->isApprox(Eigen::Vector3d(0, -0.033, 0), 1e-12));
  EXPECT_TRUE(h.volar.f_W->isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));
  EXPECT_FALSE(h.volar.half_thickness.has_value());  // no hand model
  // FINGER_i: every segment active; each points at its own web contact; 1/3 N per segment.
  for (int f = 1; f <= 5; ++f) {
    const HierarchyFinger& fi = h.fingers[f - 1];
    EXPECT_EQ(fi.finger, f);
    EXPECT_TRUE(fi.active);
    EXPECT_EQ(fi.vf, f == 1 ? 1 : 2);
    for (int s = 0; s < 3; ++s) {
      const HierarchySegment& seg = fi.segments[s];
      ASSERT_TRUE(seg.active) << f << " " << s;
      EXPECT_EQ(a.web.contacts[seg.contact].finger, f);
      EXPECT_EQ(a.web.contacts[seg.contact].segment, s);
      EXPECT_EQ(*seg.p_WQ, a.web.contacts[seg.contact].p_WQ);
      EXPECT_NEAR(seg.f_W->norm(), 1.0 / 3.0, 1e-12);
      EXPECT_FALSE(seg.radius.has_value());
    }
    for (const HierarchyJoint& j : fi.joints) {
      EXPECT_FALSE(j.flex_angle.has_value());
      EXPECT_FALSE(j.p_WJ.has_value());
    }
    EXPECT_EQ(fi.joints[3].dof, -1);  // J3 is the fingertip
  }
  // Joint DOFs: index J0 MCP, J1 PIP, J2 DIP; thumb J0 CMC flexion.
  EXPECT_EQ(h.fingers[1].joints[0].dof, kIndexMcp);
  EXPECT_EQ(h.fingers[1].joints[2].dof, kIndexDip);
  EXPECT_EQ(h.fingers[4].joints[1].dof, kLittlePip);
  EXPECT_EQ(h.fingers[0].joints[0].dof, kThumbCmcFlex);
  EXPECT_EQ(h.fingers[0].joints[2].dof, kThumbIp);
  // Thumb ABDUCT-ANGLE from the classification (no joint angles); others unknown.
  ASSERT_TRUE(h.fingers[0].abduct_angle.has_value());
  EXPECT_DOUBLE_EQ(*h.fingers[0].abduct_angle, DegToRad(32.0));
  EXPECT_FALSE(h.fingers[1].abduct_angle.has_value());
  EXPECT_FALSE(h.wrist.X_WH.has_value());
  EXPECT_FALSE(h.wrist.pitch.has_value());
}

// Kang §5.8.1 Example 3 (Fig. 46): the tripod posed by the synthesiser, with joint angles, wrist
// pose and hand model, so joints have flexion and locations.
TEST(GraspHierarchyTest, SynthesisedTripodWithHandState) {
  const HandModel model = HandModel::Make({});
  const SyntheticGrasp g = MakeSyntheticGrasp(model, SyntheticGraspKind::kTripod);
  const CollisionObject object = CollisionObject::Make(g.mesh, "disc");
  HandContactParams fine;
  fine.tolerance = 0.005;
  const HandContacts c = CalcHandContacts(model, g.q, g.X_WH, object, g.X_WO, fine);
  const Analysed a = Analyse(MakeContactWeb(c.contacts), c.thumb_abduction);
  GraspHierarchyHandState state;
  state.q = g.q;
  state.X_WH = g.X_WH;
  state.model = &model;
  const GraspHierarchy h = MakeGraspHierarchy(a.web, a.mapping.best, a.cls, a.opp, state);
  EXPECT_EQ(h.hand.grasp_name, "TRIPOD GRASP");
  EXPECT_FALSE(h.hand.volar);
  EXPECT_TRUE(h.hand.fingertip);
  EXPECT_EQ(h.hand.configuration, a.mapping.best.notation);
  // Palm, ring and little do not touch: inactive and in no VF.
  EXPECT_FALSE(h.volar.active);
  EXPECT_EQ(h.volar.vf, -1);
  EXPECT_FALSE(h.volar.p_WQ.has_value());
  const HandPose pose = model.CalcForwardKinematics(g.q);
  ASSERT_TRUE(h.volar.half_thickness.has_value());
  EXPECT_DOUBLE_EQ(*h.volar.half_thickness, std::abs(pose.p_HP.z()));
  EXPECT_GT(*h.volar.half_thickness, 0.005);
  EXPECT_LT(*h.volar.half_thickness, 0.03);
  for (int f : {4, 5}) {
    EXPECT_FALSE(h.fingers[f - 1].active);
    EXPECT_EQ(h.fingers[f - 1].vf, -1);
  }
  for (int f : {1, 2, 3}) {
    EXPECT_TRUE(h.fingers[f - 1].active);
    EXPECT_TRUE(h.fingers[f - 1].segments[2].active);  // fingertips
    EXPECT_FALSE(h.fingers[f - 1].segments[0].active);
  }
  // Joint slots are the joint angles and the forward kinematics mapped into W.
  EXPECT_DOUBLE_EQ(*h.fingers[1].joints[1].flex_angle, g.q[kIndexPip]);
  EXPECT_DOUBLE_EQ(*h.fingers[0].joints[1].flex_angle, g.q[kThumbMcp]);
  EXPECT_FALSE(h.fingers[1].joints[3].flex_angle.has_value());
  for (int f = 1; f <= 5; ++f) {
    for (int k = 0; k < 4; ++k) {
      EXPECT_TRUE(h.fingers[f - 1].joints[k].p_WJ->isApprox(g.X_WH * pose.p_HJ[f - 1][k], 1e-12));
    }
    EXPECT_DOUBLE_EQ(*h.fingers[f - 1].segments[1].radius, model.segment((f - 1) * 3 + 1).radius);
    EXPECT_DOUBLE_EQ(*h.fingers[f - 1].segments[2].length, model.segment((f - 1) * 3 + 2).length);
    EXPECT_DOUBLE_EQ(*h.fingers[f - 1].radius, model.segment((f - 1) * 3).radius);
  }
  // ABDUCT-ANGLE: the abduction DOFs; the thumb's is the CMC abduction = CalcThumbAbduction.
  EXPECT_DOUBLE_EQ(*h.fingers[0].abduct_angle, c.thumb_abduction);
  EXPECT_DOUBLE_EQ(*h.fingers[2].abduct_angle, g.q[kMiddleAbd]);
  // WRIST: Z-Y-X angles that rebuild R_WH.
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(*h.wrist.yaw, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(*h.wrist.pitch, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(*h.wrist.roll, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  EXPECT_TRUE(R.isApprox(g.X_WH.linear(), 1e-12));
}

TEST(GraspHierarchyTest, WristAnglesOfAKnownRotation) {
  const ContactWeb web = PowerWeb();
  const Analysed a = Analyse(web, DegToRad(32.0));
  GraspHierarchyHandState state;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(DegToRad(16.48), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(DegToRad(-34.2), Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();  // the §5.8.3 WRIST: pitch -34.2°, yaw 16.48°
  X.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
  state.X_WH = X;
  const GraspHierarchy h = MakeGraspHierarchy(a.web, a.mapping.best, a.cls, a.opp, state);
  EXPECT_NEAR(RadToDeg(*h.wrist.pitch), -34.2, 1e-9);
  EXPECT_NEAR(RadToDeg(*h.wrist.yaw), 16.48, 1e-9);
  EXPECT_NEAR(*h.wrist.roll, 0.0, 1e-12);
  // Joint locations need the model too; with X_WH alone they stay unknown.
  EXPECT_FALSE(h.fingers[1].joints[0].p_WJ.has_value());
}

TEST(GraspHierarchyTest, InconsistentInputsThrow) {
  const Analysed a = Analyse(PowerWeb(), DegToRad(32.0));
  const ContactWeb tripod = MakeContactWeb({testing::MakeContact(1, 2, Eigen::Vector3d(0, -0.01, 0), Eigen::Vector3d(0, -1, 0)),
                                            testing::MakeContact(2, 2, Eigen::Vector3d(0.01, 0.01, 0), Eigen::Vector3d(0, 1, 0))});
  // The power configuration names the palm, which does not touch the two-finger web.
  EXPECT_THAT([&] { MakeGraspHierarchy(tripod, a.mapping.best, a.cls, {}); },
              ThrowsMessage<InternalError>(HasSubstr("grasp hierarchy: VF0 holds finger 0, which does not touch")));
  VirtualFingerConfiguration missing = a.mapping.best;
  missing.vfs.pop_back();
  EXPECT_THAT([&] { MakeGraspHierarchy(a.web, missing, a.cls, {}); },
              ThrowsMessage<InternalError>(HasSubstr("touching finger 2 is in no VF")));
  std::vector<OppositionSpace> bad = a.opp;
  bad[2].vf_b = 3;
  EXPECT_THAT([&] { MakeGraspHierarchy(a.web, a.mapping.best, a.cls, bad); },
              ThrowsMessage<InternalError>(HasSubstr("OPP2 names VFs 1, 3")));
  GraspHierarchyHandState state;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() *= 2.0;
  state.X_WH = X;
  EXPECT_THAT([&] { MakeGraspHierarchy(a.web, a.mapping.best, a.cls, a.opp, state); },
              ThrowsMessage<InputError>(HasSubstr("grasp hierarchy: X_WH: expected a rigid transform")));
  state.X_WH.reset();
  HandJoints q = HandJoints::Zero();
  q[kIndexPip] = std::nan("");
  state.q = q;
  EXPECT_THAT([&] { MakeGraspHierarchy(a.web, a.mapping.best, a.cls, a.opp, state); },
              ThrowsMessage<InputError>(StrEq("grasp hierarchy: joint 'index_pip': expected a finite angle, got nan")));
}

TEST(GraspHierarchyTest, SchemaNames) {
  EXPECT_EQ(HierarchyFingerName(2), "FINGER2");
  EXPECT_EQ(HierarchyJointName(2, 3), "FINGER2-J3");
  EXPECT_EQ(HierarchySegmentName(5, 0), "FINGER5-S0");
}

}  // namespace
}  // namespace pbd
