// The grasp abstraction hierarchy written out (io/grasp_hierarchy_json.h): JSON values (SI) and the
// §5.8.3 schema text (cm, degrees) for Kang §5.6.1 Example 1 and a posed power grasp.
#include "io/grasp_hierarchy_json.h"

#include <cmath>
#include <cstdio>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/units.h"
#include "tests/core/contact_support.h"

namespace pbd {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;
using ::testing::StrEq;
using ::testing::ThrowsMessage;

struct Built {
  ContactWeb web;
  VirtualFingerMapping mapping;
  GraspClassification cls;
  std::vector<OppositionSpace> opp;
};
Built Build(const std::vector<ContactPoint>& contacts, std::optional<double> thumb_abduction) {
  Built b;
  b.web = MakeContactWeb(contacts);
  b.mapping = CalcVirtualFingerMapping(b.web);
  b.cls = ClassifyGrasp(b.web, b.mapping, thumb_abduction);
  b.opp = CalcOppositionSpaces(b.web, b.mapping.best);
  return b;
}

// Kang §5.6.1 Example 1: thumb against index + middle, unit parallel forces: {(1)(23)}, C_eff 1/√2.
GraspHierarchy Example1() {
  const Built b = Build({testing::MakeContact(1, 2, Eigen::Vector3d(0, -0.015, 0), Eigen::Vector3d(0, -1, 0)),
                         testing::MakeContact(2, 2, Eigen::Vector3d(-0.01, 0.015, 0), Eigen::Vector3d(0, 1, 0)),
                         testing::MakeContact(3, 2, Eigen::Vector3d(0.01, 0.015, 0), Eigen::Vector3d(0, 1, 0))},
                        std::nullopt);
  return MakeGraspHierarchy(b.web, b.mapping.best, b.cls, b.opp);
}

TEST(GraspHierarchySchemaTest, Example1Frames) {
  const std::string s = FormatGraspHierarchySchema(Example1());
  EXPECT_THAT(s, StartsWith("{{ WRIST+HAND\n   HAS-MEMBER: WRIST HAND\n   N-FRAMES: 1\n   ACTIVE: T}}\n"
                            "  {{ WRIST\n     MEMBER-OF: WRIST+HAND}}\n"));
  EXPECT_THAT(s, HasSubstr("  {{ HAND\n"
                           "     MEMBER-OF: WRIST+HAND\n"
                           "     HAS-MEMBER: VOLAR VF0 VF1 OPP0 FINGER1 FINGER2 FINGER3 FINGER4 FINGER5\n"
                           "     GRASP: \"TRIPOD GRASP\"\n"
                           "     GRASP-ID: tripod\n"
                           "     POWER: NIL\n"
                           "     EFFECTIVE-COHESIVE-INDEX: 0.707\n"
                           "     CONFIGURATION: {(1)(23)}\n"
                           "     CONTACT-CODE: 001110 ; little .. palm\n"
                           "     N0: 3\n"
                           "     N1: 3\n"
                           "     ACTIVE: T}}\n"));
  EXPECT_THAT(s, Not(HasSubstr("GAUSS-VALUES")));  // non-volar
  EXPECT_THAT(s, HasSubstr("    {{ VOLAR\n       MEMBER-OF: HAND\n       ACTIVE: NIL}}\n"));
  // Parallel unit forces: m = 1, so VF1 = {index, middle} has cohesive index 1 (§5.6.1).
  EXPECT_THAT(s, HasSubstr("    {{ VF1\n       MEMBER-OF: OPP0 HAND\n       HAS-MEMBER: FINGER2 FINGER3\n"
                           "       COHESIVE-INDEX: 1.000\n       SPAN: 2}}\n"));
  // Directly opposed forces: S = 1 - 1·(1 + (-1))/2 = 1 (§5.9).
  EXPECT_THAT(s, HasSubstr("    {{ OPP0\n       MEMBER-OF: HAND\n       HAS-MEMBER: VF0 VF1\n"
                           "       TYPE: \"Pad opposition\"\n       STRENGTH: 1.000}}\n"));
  EXPECT_THAT(s, HasSubstr("    {{ FINGER1 ; thumb\n       INSTANCE: FINGER\n       MEMBER-OF: VF0 HAND\n"
                           "       HAS-MEMBER: FINGER1-J0 FINGER1-J1 FINGER1-J2 FINGER1-J3 FINGER1-S0 FINGER1-S1 FINGER1-S2\n"
                           "       ACTIVE: T}}\n"));
  EXPECT_THAT(s, HasSubstr("      {{ FINGER1-J3 ; the fingertip\n         MEMBER-OF: FINGER1}}\n"));
  // cm, and the thumb's 1 N against the outward normal (0, -1, 0); no "-0.00".
  EXPECT_THAT(s, HasSubstr("      {{ FINGER2-S2\n         MEMBER-OF: FINGER2\n         CONTACT-LOCATION: (-1.00 1.50 0.00)\n"
                           "         FORCE: (0.000 -1.000 0.000) ; in N\n         ACTIVE: T}}\n"));
  EXPECT_THAT(s, HasSubstr("      {{ FINGER1-S2\n         MEMBER-OF: FINGER1\n         CONTACT-LOCATION: (0.00 -1.50 0.00)\n"
                           "         FORCE: (0.000 1.000 0.000) ; in N\n"));
  EXPECT_THAT(s, HasSubstr("    {{ FINGER4 ; ring\n       INSTANCE: FINGER\n       MEMBER-OF: HAND\n"));
  EXPECT_THAT(s, HasSubstr("      {{ FINGER5-S2\n         MEMBER-OF: FINGER5\n         ACTIVE: NIL}}\n"));
  // 1 + 1 + 1 + 1 + 2 + 1 (VOLAR, VFs, OPP) + 5 × (1 + 4 + 3) frames.
  int frames = 0;
  for (size_t p = s.find("{{ "); p != std::string::npos; p = s.find("{{ ", p + 1)) ++frames;
  EXPECT_EQ(frames, 1 + 1 + 1 + 1 + 2 + 1 + 5 * 8);
  EXPECT_EQ(s.back(), '\n');
}

TEST(GraspHierarchyJsonTest, Example1Values) {
  const std::string text = WriteGraspHierarchyJson(Example1());
  EXPECT_EQ(text, WriteGraspHierarchyJson(Example1()));  // deterministic
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j.at("format"), "pbd-grasp-hierarchy");
  EXPECT_EQ(j.at("version"), 1);
  EXPECT_EQ(j.at("units").at("length"), "m");
  EXPECT_EQ(j.at("wrist").at("member_of"), nlohmann::json::array({"WRIST+HAND"}));
  EXPECT_TRUE(j.at("wrist").at("X_WH").is_null());
  const nlohmann::json& hand = j.at("hand");
  EXPECT_NEAR(hand.at("effective_cohesive_index").get<double>(), 1.0 / std::sqrt(2.0), 1e-12);
  EXPECT_EQ(hand.at("configuration"), "{(1)(23)}");
  EXPECT_EQ(hand.at("grasp_id"), "tripod");
  EXPECT_EQ(hand.at("n_fingers"), 3);
  EXPECT_TRUE(hand.at("gauss_values").is_null());
  EXPECT_EQ(j.at("volar").at("active"), false);
  EXPECT_TRUE(j.at("volar").at("vf").is_null());
  ASSERT_EQ(j.at("virtual_fingers").size(), 2u);
  EXPECT_EQ(j.at("virtual_fingers")[1].at("fingers"), nlohmann::json::array({2, 3}));
  EXPECT_EQ(j.at("virtual_fingers")[1].at("member_of"), nlohmann::json::array({"OPP0", "HAND"}));
  EXPECT_DOUBLE_EQ(j.at("oppositions")[0].at("strength").get<double>(), 1.0);
  EXPECT_EQ(j.at("oppositions")[0].at("type_id"), "pad");
  const nlohmann::json& thumb = j.at("fingers")[0];
  EXPECT_EQ(thumb.at("name"), "FINGER1");
  EXPECT_EQ(thumb.at("vf"), "VF0");
  EXPECT_TRUE(thumb.at("abduct_angle").is_null());
  EXPECT_EQ(thumb.at("joints")[0].at("dof"), "thumb_cmc_flex");
  EXPECT_TRUE(thumb.at("joints")[3].at("dof").is_null());
  const nlohmann::json& tip = thumb.at("segments")[2];
  EXPECT_EQ(tip.at("active"), true);
  EXPECT_DOUBLE_EQ(tip.at("contact_location")[1].get<double>(), -0.015);
  EXPECT_DOUBLE_EQ(tip.at("force")[1].get<double>(), 1.0);
  EXPECT_TRUE(thumb.at("segments")[0].at("contact_location").is_null());
  EXPECT_TRUE(j.at("fingers")[3].at("vf").is_null());
  EXPECT_EQ(j.at("fingers")[3].at("active"), false);
}

TEST(GraspHierarchyJsonTest, NonFiniteNumberIsAnInputError) {
  GraspHierarchy h = Example1();
  h.oppositions[0].strength = std::nan("");
  EXPECT_THAT([&] { WriteGraspHierarchyJson(h); },
              ThrowsMessage<InputError>(StrEq("grasp hierarchy: oppositions[0].strength: expected a finite number, got nan")));
}

std::string Cm(const Eigen::Vector3d& p) {
  char buf[128];
  std::snprintf(buf, sizeof(buf), "(%.2f %.2f %.2f)", MToCm(p.x()), MToCm(p.y()), MToCm(p.z()));
  return buf;
}

// A volar grasp with the §5.8.3 WRIST angles and FINGER1 (there: the index) joint angles.
TEST(GraspHierarchySchemaTest, PosedPowerGraspSlots) {
  std::vector<ContactPoint> c{testing::MakeContact(0, 0, Eigen::Vector3d(0, -0.033, 0), Eigen::Vector3d(0, -1, 0))};
  for (int f = 2; f <= 5; ++f) {
    c.push_back(testing::MakeContact(f, 1, Eigen::Vector3d(0.02 - 0.015 * (f - 2), 0, 0.033), Eigen::Vector3d(0, 0, 1)));
  }
  c.push_back(testing::MakeContact(1, 2, Eigen::Vector3d(0.04, 0, -0.033), Eigen::Vector3d(0, 0, -1)));
  const Built b = Build(c, DegToRad(32.0));
  const HandModel model = HandModel::Make({});
  HandJoints q = HandJoints::Zero();
  q[kIndexMcp] = DegToRad(22.3);
  q[kIndexPip] = DegToRad(42.6);
  q[kIndexDip] = DegToRad(11.0);
  q[kIndexAbd] = DegToRad(0.3);
  q[kThumbCmcAbd] = DegToRad(32.0);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(DegToRad(16.48), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(DegToRad(-34.2), Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.05, -0.0151, -0.0637);
  GraspHierarchyHandState state;
  state.q = q;
  state.X_WH = X;
  state.model = &model;
  const GraspHierarchy h = MakeGraspHierarchy(b.web, b.mapping.best, b.cls, b.opp, state);
  const std::string s = FormatGraspHierarchySchema(h);
  EXPECT_THAT(s, HasSubstr("  {{ WRIST\n     MEMBER-OF: WRIST+HAND\n     POSITION: (5.00 -1.51 -6.37) ; in cm\n"
                           "     ROLL: 0.00 ; in degrees\n     PITCH: -34.20\n     YAW: 16.48}}\n"));
  char gauss[128];
  std::snprintf(gauss, sizeof(gauss), "GAUSS-VALUES: (%.3f %.3f %.3f)\n", b.cls.gauss_values[0], b.cls.gauss_values[1],
                b.cls.gauss_values[2]);
  EXPECT_THAT(s, HasSubstr(gauss));
  EXPECT_THAT(s, HasSubstr("     POWER: T\n"));
  const HandPose pose = model.CalcForwardKinematics(q);
  char half[64];
  std::snprintf(half, sizeof(half), "HALF-THICKNESS: %.2f\n", MToCm(std::abs(pose.p_HP.z())));
  EXPECT_THAT(s, HasSubstr("    {{ VOLAR\n       MEMBER-OF: VF0 HAND\n       CONTACT-LOCATION: (0.00 -3.30 0.00) ; in cm\n       " +
                           std::string(half) + "       ACTIVE: T}}\n"));
  char radius[64];
  std::snprintf(radius, sizeof(radius), "RADIUS: %.2f ; in cm\n", MToCm(model.segment(3).radius));
  EXPECT_THAT(s, HasSubstr("       " + std::string(radius) + "       ABDUCT-ANGLE: 0.3 ; in degrees\n       ACTIVE: T}}\n"));
  EXPECT_THAT(s, HasSubstr("{{ FINGER1 ; thumb\n"));
  EXPECT_THAT(s, HasSubstr("ABDUCT-ANGLE: 32.0 ; in degrees\n"));
  EXPECT_THAT(s, HasSubstr("      {{ FINGER2-J0 ; index_mcp\n         MEMBER-OF: FINGER2\n         FLEX-ANGLE: 22.3\n"
                           "         LOCATION: " + Cm(X * pose.p_HJ[1][0]) + "}}\n"));
  EXPECT_THAT(s, HasSubstr("      {{ FINGER2-J1 ; index_pip\n         MEMBER-OF: FINGER2\n         FLEX-ANGLE: 42.6\n"));
  EXPECT_THAT(s, HasSubstr("      {{ FINGER2-J3 ; the fingertip\n         MEMBER-OF: FINGER2\n         LOCATION: " +
                           Cm(X * pose.p_HJ[1][3]) + "}}\n"));
  // JSON: the pose and joint values in SI.
  const nlohmann::json j = nlohmann::json::parse(WriteGraspHierarchyJson(h));
  EXPECT_NEAR(j.at("wrist").at("pitch").get<double>(), DegToRad(-34.2), 1e-12);
  EXPECT_DOUBLE_EQ(j.at("wrist").at("X_WH").at("p")[2].get<double>(), -0.0637);
  EXPECT_DOUBLE_EQ(j.at("wrist").at("X_WH").at("R")[1][0].get<double>(), X.linear()(1, 0));
  EXPECT_DOUBLE_EQ(j.at("fingers")[1].at("joints")[1].at("flex_angle").get<double>(), DegToRad(42.6));
  EXPECT_DOUBLE_EQ(j.at("volar").at("half_thickness").get<double>(), std::abs(pose.p_HP.z()));
  EXPECT_EQ(j.at("hand").at("gauss_values").size(), 3u);
}

}  // namespace
}  // namespace pbd
