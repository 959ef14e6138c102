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

// The kinds the synthesiser currently produces with their intended contact pattern (see
// docs/grasp-recognition.md "Synthetic grasps": the others are listed there as not yet achieved).
const SyntheticGraspKind kRecognisedKinds[] = {
    SyntheticGraspKind::kCylindricalPower, SyntheticGraspKind::kCoalHammerType1, SyntheticGraspKind::kCoalHammerType2,
    SyntheticGraspKind::kSphericalPower, SyntheticGraspKind::kLateralPinch};

TEST(GraspSynthesizerTest, GraspsAreRecognisedWithTheIntendedLabel) {
  const HandModel model = HandModel::Make({});
  for (SyntheticGraspKind kind : kRecognisedKinds) {
    const SyntheticGrasp g = MakeSyntheticGrasp(model, kind);
    const Recognised r = Recognise(model, g);
    EXPECT_FALSE(r.contacts.penetrating) << SyntheticGraspKindName(kind);
    EXPECT_EQ(r.web.volar, kind != SyntheticGraspKind::kLateralPinch) << SyntheticGraspKindName(kind);
    EXPECT_EQ(r.classification.label.type, g.intended.type) << SyntheticGraspKindName(kind);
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
}

TEST(GraspSynthesizerTest, TripodIsAFingertipGraspAtA5mmToleranceButCompositeAt1cm) {
  // With this hand model a fingertip touching a 5 mm plate's rim leaves the middle segment's
  // capsule ~0.8 cm away, inside §6.3.3's 1.0 cm tolerance: the grasp is then composite (N1 > N0),
  // as the thesis found for its real five-fingered prismatic grasp. At 5 mm it is the tripod.
  const HandModel model = HandModel::Make({});
  const SyntheticGrasp g = MakeSyntheticGrasp(model, SyntheticGraspKind::kTripod);
  const CollisionObject object = CollisionObject::Make(g.mesh, "disc");
  HandContactParams fine;
  fine.tolerance = 0.005;
  const HandContacts c = CalcHandContacts(model, g.q, g.X_WH, object, g.X_WO, fine);
  EXPECT_FALSE(c.penetrating);
  const ContactWeb web = MakeContactWeb(c.contacts);
  EXPECT_EQ(web.touching_fingers, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(web.n1, 3);
  const GraspClassification cls = ClassifyGrasp(web, CalcVirtualFingerMapping(web), c.thumb_abduction);
  EXPECT_EQ(cls.label.type, GraspType::kTripod);
  const Recognised coarse = Recognise(model, g);
  EXPECT_GT(coarse.web.n1, coarse.web.n0);
  EXPECT_FALSE(coarse.classification.fingertip);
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
    EXPECT_LT(nearest, 0.0015) << SyntheticGraspKindName(kind);  // something stopped on the object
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
