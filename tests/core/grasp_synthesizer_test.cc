#include "core/grasp_synthesizer.h"

#include <gtest/gtest.h>

#include "core/contact_web.h"
#include "core/error.h"
#include "core/hand_contacts.h"
#include "core/units.h"
#include "core/virtual_finger.h"

namespace pbd {
namespace {

struct Recognised {
  GraspClassification classification;
  ContactWeb web;
  VirtualFingerMapping mapping;
  HandContacts contacts;
};

Recognised Recognise(const HandModel& model, const SyntheticGrasp& g) {
  const CollisionObject object = CollisionObject::Make(g.mesh, "object");
  Recognised r;
  r.contacts = CalcHandContacts(model, g.q, g.X_WH, object, g.X_WO);
  r.web = MakeContactWeb(r.contacts.contacts);
  r.mapping = CalcVirtualFingerMapping(r.web);
  r.classification = ClassifyGrasp(r.web, r.mapping, r.contacts.thumb_abduction);
  return r;
}

// Every kind the synthesiser produces, each recognised with its intended label
// (docs/grasp-recognition.md "Synthetic grasps").
const SyntheticGraspKind kRecognisedKinds[] = {
    SyntheticGraspKind::kCylindricalPower, SyntheticGraspKind::kCoalHammerType1, SyntheticGraspKind::kCoalHammerType2,
    SyntheticGraspKind::kSphericalPower, SyntheticGraspKind::kTripod, SyntheticGraspKind::kPrismaticPrecision,
    SyntheticGraspKind::kLateralPinch};

TEST(GraspSynthesizerTest, GraspsAreRecognisedWithTheIntendedLabel) {
  const HandModel model = HandModel::Make({});
  for (SyntheticGraspKind kind : kRecognisedKinds) {
    const SyntheticGrasp g = MakeSyntheticGrasp(model, kind);
    const Recognised r = Recognise(model, g);
    EXPECT_FALSE(r.contacts.penetrating) << SyntheticGraspKindName(kind);
    const bool power = kind != SyntheticGraspKind::kLateralPinch && kind != SyntheticGraspKind::kTripod &&
                       kind != SyntheticGraspKind::kPrismaticPrecision;
    EXPECT_EQ(r.web.volar, power) << SyntheticGraspKindName(kind);
    if (!power && kind != SyntheticGraspKind::kLateralPinch) {
      EXPECT_EQ(r.web.n0, r.web.n1) << SyntheticGraspKindName(kind);  // fingertips only
    }
    EXPECT_EQ(r.classification.label.type, g.intended.type) << SyntheticGraspKindName(kind) << ": " << r.mapping.best.notation
                                                            << " N0 " << r.web.n0 << " N1 " << r.web.n1;
    EXPECT_EQ(r.classification.label.n_fingers, g.intended.n_fingers) << SyntheticGraspKindName(kind);
  }
}

TEST(GraspSynthesizerTest, ThumbDecidesTheCoalHammerTypes) {
  // Kang §5.7.1: type 1 — the thumb does not touch, {(0)(2345)}; type 2 — abducted (> 20°) on it.
  const HandModel model = HandModel::Make({});
  const Recognised t1 = Recognise(model, MakeSyntheticGrasp(model, SyntheticGraspKind::kCoalHammerType1));
  EXPECT_TRUE(t1.web.intradigital[1].empty());
  EXPECT_EQ(t1.mapping.best.notation, "{(0)(2345)}");
  const Recognised t2 = Recognise(model, MakeSyntheticGrasp(model, SyntheticGraspKind::kCoalHammerType2));
  EXPECT_FALSE(t2.web.intradigital[1].empty());
  EXPECT_GT(t2.contacts.thumb_abduction, DegToRad(20));
  EXPECT_EQ(t2.mapping.best.notation, "{(0)(1)(2345)}");
  // Round the cylinder's side, mid-length, "at an angle to the cylindrical object axis" (§5.8) —
  // not over an end, where its contacts would sit on the rim.
  for (const ContactPoint& c : t2.web.contacts) {
    EXPECT_LT(std::abs(c.n_W.z()), 0.05) << "finger " << c.finger << " segment " << c.segment;
    EXPECT_GT(c.p_WQ.z(), 0.02);
    EXPECT_LT(c.p_WQ.z(), 0.13);
  }
  // C_eff well inside the cylindrical category (τ boundaries 0.498 and 0.599).
  EXPECT_GT(t2.mapping.best.c_eff, 0.52);
  EXPECT_LT(t2.mapping.best.c_eff, 0.57);
}

// The fingertip grasps (core/fingertip_grasp.h): each touching digit by its distal segment only,
// at §6.3.3's 1 cm tolerance — the tripod's thumb, index and middle on the disc's rim, the
// prismatic grasp's five digits on the plate's long edges (Kang §8.5's {(1)(2345)}).
TEST(GraspSynthesizerTest, FingertipGraspsTouchByTheDistalSegmentsOnly) {
  const HandModel model = HandModel::Make({});
  const Recognised tripod = Recognise(model, MakeSyntheticGrasp(model, SyntheticGraspKind::kTripod));
  EXPECT_FALSE(tripod.contacts.penetrating);
  EXPECT_EQ(tripod.web.touching_fingers, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(tripod.web.contact_code, "001110");
  EXPECT_EQ(tripod.web.n0, 3);
  EXPECT_EQ(tripod.web.n1, 3);
  EXPECT_TRUE(tripod.classification.fingertip);
  EXPECT_EQ(tripod.classification.label.type, GraspType::kTripod);
  const Recognised prismatic = Recognise(model, MakeSyntheticGrasp(model, SyntheticGraspKind::kPrismaticPrecision));
  EXPECT_FALSE(prismatic.contacts.penetrating);
  EXPECT_EQ(prismatic.web.contact_code, "111110");
  EXPECT_EQ(prismatic.web.n0, 5);
  EXPECT_EQ(prismatic.web.n1, 5);
  EXPECT_EQ(prismatic.mapping.best.notation, "{(1)(2345)}");
  EXPECT_EQ(prismatic.classification.label.type, GraspType::kPrismaticPrecision);
  EXPECT_EQ(prismatic.classification.label.n_fingers, 5);
  for (const ContactPoint& c : prismatic.contacts.contacts) EXPECT_EQ(c.segment, 2) << "finger " << c.finger;
}

TEST(GraspSynthesizerTest, LateralPinchTouchesOnlyWithThumbAndIndex) {
  const HandModel model = HandModel::Make({});
  const Recognised r = Recognise(model, MakeSyntheticGrasp(model, SyntheticGraspKind::kLateralPinch));
  EXPECT_EQ(r.web.touching_fingers, (std::vector<int>{1, 2}));
  EXPECT_GT(r.web.n1, r.web.n0);  // composite: more than the fingertips
  EXPECT_TRUE(r.classification.power);
}

TEST(GraspSynthesizerTest, CylindricalPowerWrapsAllFiveFingersAsThesisConfiguration) {
  const HandModel model = HandModel::Make({});
  const Recognised r = Recognise(model, MakeSyntheticGrasp(model, SyntheticGraspKind::kCylindricalPower));
  EXPECT_EQ(r.web.contact_code, "111111");
  EXPECT_EQ(r.mapping.best.notation, "{(0)(1)(2345)}");  // Kang Table 8 expts 2, 4, 6
  EXPECT_LT(r.contacts.thumb_abduction, DegToRad(20));
}

TEST(GraspSynthesizerTest, ClosedJointsStayWithinLimitsAndLinksTouch) {
  const HandModel model = HandModel::Make({});
  for (SyntheticGraspKind kind : kRecognisedKinds) {
    const SyntheticGrasp g = MakeSyntheticGrasp(model, kind);
    EXPECT_TRUE(FindLimitViolations(model, g.q).empty()) << SyntheticGraspKindName(kind);
    const CollisionObject object = CollisionObject::Make(g.mesh, "object");
    const HandContacts c = CalcHandContacts(model, g.q, g.X_WH, object, g.X_WO);
    double nearest = 1.0;
    for (const HandPartProximity& p : c.parts) nearest = std::min(nearest, p.distance);
    EXPECT_GE(nearest, 0.0) << SyntheticGraspKindName(kind);
    // Something stopped on the object: a closing link at 1 mm, a fingertip grasp's tips 3 ± 1.5 mm off.
    const bool fingertip = kind == SyntheticGraspKind::kTripod || kind == SyntheticGraspKind::kPrismaticPrecision;
    EXPECT_LT(nearest, fingertip ? 0.0046 : 0.0015) << SyntheticGraspKindName(kind);
  }
}

TEST(GraspSynthesizerTest, CloseHandOnObjectRejectsBadInput) {
  const HandModel model = HandModel::Make({});
  const CollisionObject object = CollisionObject::Make(MakeSyntheticGraspObject(SyntheticGraspKind::kSphericalPower), "s");
  HandJoints q = HandJoints::Zero();
  q[kThumbIp] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(CloseHandOnObject(model, q, Eigen::Isometry3d::Identity(), object, Eigen::Isometry3d::Identity(),
                                 {true, true, true, true, true}),
               InputError);
  EXPECT_THROW(MakeSyntheticGrasp(model, SyntheticGraspKind::kTripod, TriangleMesh{}), InputError);
}

TEST(GraspSynthesizerTest, IntendedLabelsNameTheGraspTypes) {
  EXPECT_EQ(IntendedGraspLabel(SyntheticGraspKind::kPrismaticPrecision).n_fingers, 5);
  for (SyntheticGraspKind kind : AllSyntheticGraspKinds())
    EXPECT_STREQ(GraspTypeId(IntendedGraspLabel(kind).type), SyntheticGraspKindName(kind));
}

}  // namespace
}  // namespace pbd
