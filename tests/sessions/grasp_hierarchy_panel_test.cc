// The grasp abstraction hierarchy as a tree panel and as text (sessions/grasp_hierarchy_panel.h),
// from the bundled §5.8.3-like power grasp; the golden image of its tree (Kang Figs. 40, 44).
#include "sessions/grasp_hierarchy_panel.h"

#include <cstdio>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/hand_model.h"
#include "core/units.h"
#include "tests/render/golden.h"
#include "tests/test_support.h"

namespace pbd {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const GraspReport& Power() {
  static const GraspReport r = CalcGraspReport(testing::AssetDir() / "grasps" / "power_cylinder_thumb_abducted.json");
  return r;
}
const GraspReport& Example1() {
  static const GraspReport r = CalcGraspReport(testing::AssetDir() / "grasps" / "example1_prismatic_three_finger.json");
  return r;
}

std::vector<std::string> Titles(const render::TreePanelData& d, const std::vector<int>& nodes) {
  std::vector<std::string> t;
  for (int i : nodes) t.push_back(d.nodes[i].title);
  return t;
}

// Type 2 coal-hammer (§5.8.1 Example 2, Fig. 44): VF0 = {palm}, VF1 = {thumb}, VF2 = four fingers.
TEST(GraspHierarchyPanelTest, PowerGraspTree) {
  const GraspHierarchy h = MakeGraspHierarchy(Power());
  const render::TreePanelData d = MakeGraspHierarchyTreeData(h);
  EXPECT_EQ(d.title, "Grasp abstraction hierarchy");
  ASSERT_EQ(d.root, 0);
  // 1 root + WRIST + HAND + 3 OPP + 3 VF + VOLAR + 5 fingers; every finger is in a VF.
  ASSERT_EQ(d.nodes.size(), 15u);
  EXPECT_EQ(d.nodes[0].title, "WRIST+HAND");
  EXPECT_THAT(Titles(d, d.nodes[0].children), ElementsAre("WRIST", "HAND"));
  const render::TreePanelNode& hand = d.nodes[d.nodes[0].children[1]];
  EXPECT_THAT(Titles(d, hand.children), ElementsAre("OPP0", "OPP1", "OPP2", "VF0", "VF1", "VF2"));
  // The grasp name, wrapped at 28 characters to fit a node.
  ASSERT_EQ(hand.lines.size(), 5u);
  EXPECT_EQ(hand.lines[0], "TYPE 2 'COAL-HAMMER'");
  EXPECT_EQ(hand.lines[1], "CYLINDRICAL GRASP");
  char c_eff[64];
  std::snprintf(c_eff, sizeof(c_eff), "C_eff %.3f \xC2\xB7 {(0)(1)(2345)}", h.hand.effective_cohesive_index);
  EXPECT_EQ(hand.lines[2], c_eff);
  EXPECT_EQ(hand.lines[3], "code 111111 \xC2\xB7 N0 6 \xC2\xB7 N1 16");
  EXPECT_EQ(hand.lines[4], "power \xC2\xB7 volar");
  const render::TreePanelNode& vf0 = d.nodes[hand.children[3]];
  const render::TreePanelNode& vf2 = d.nodes[hand.children[5]];
  EXPECT_THAT(Titles(d, vf0.children), ElementsAre("VOLAR"));
  EXPECT_THAT(Titles(d, vf2.children), ElementsAre("FINGER2", "FINGER3", "FINGER4", "FINGER5"));
  EXPECT_EQ(vf2.lines[0], "{index middle ring little}");
  EXPECT_THAT(vf2.lines[1], HasSubstr("span 4"));
  // Finger nodes: all three segments touch; the thumb shows its abduction.
  const render::TreePanelNode& index = d.nodes[vf2.children[0]];
  EXPECT_EQ(index.lines[0], "index (active)");
  EXPECT_EQ(index.lines[1], "S0 S1 S2 \xE2\x97\x8F\xE2\x97\x8F\xE2\x97\x8F");
  const render::TreePanelNode& thumb = d.nodes[d.nodes[hand.children[4]].children[0]];
  EXPECT_EQ(thumb.title, "FINGER1");
  EXPECT_EQ(thumb.lines[2], "abduct 32.0\xC2\xB0");
  // Highlighted: the branch of the recognised grasp and the strongest opposition only.
  EXPECT_TRUE(d.nodes[0].highlighted);
  EXPECT_FALSE(d.nodes[d.nodes[0].children[0]].highlighted);  // WRIST
  EXPECT_TRUE(hand.highlighted);
  int strongest = 0;
  for (int k = 1; k < 3; ++k) {
    if (h.oppositions[k].strength > h.oppositions[strongest].strength) strongest = k;
  }
  for (int k = 0; k < 3; ++k) {
    const render::TreePanelNode& o = d.nodes[hand.children[k]];
    EXPECT_EQ(o.highlighted, k == strongest) << k;
    EXPECT_EQ(o.lines[0], "VF" + std::to_string(h.oppositions[k].vf_a) + " \xE2\x86\x94 VF" + std::to_string(h.oppositions[k].vf_b));
  }
  for (int k = 3; k < 6; ++k) EXPECT_TRUE(d.nodes[hand.children[k]].highlighted);
  // A tree: every node but the root has exactly one parent.
  std::vector<int> parents(d.nodes.size(), 0);
  for (const render::TreePanelNode& n : d.nodes) {
    for (int c : n.children) ++parents[c];
  }
  EXPECT_EQ(parents[0], 0);
  for (size_t i = 1; i < parents.size(); ++i) EXPECT_EQ(parents[i], 1) << i;
}

// Example 1 (§5.6.1): the palm, ring and little touch nothing and hang from HAND, not highlighted.
TEST(GraspHierarchyPanelTest, InactiveElementsHangFromHand) {
  const render::TreePanelData d = MakeGraspHierarchyTreeData(MakeGraspHierarchy(Example1()), "t");
  const render::TreePanelNode& hand = d.nodes[d.nodes[0].children[1]];
  EXPECT_THAT(Titles(d, hand.children), ElementsAre("OPP0", "VF0", "VF1", "VOLAR", "FINGER4", "FINGER5"));
  for (int k = 3; k < 6; ++k) EXPECT_FALSE(d.nodes[hand.children[k]].highlighted);
  EXPECT_EQ(d.nodes[hand.children[4]].lines[0], "ring (inactive)");
  EXPECT_EQ(d.nodes[hand.children[4]].lines[1], "S0 S1 S2 \xE2\x97\x8B\xE2\x97\x8B\xE2\x97\x8B");
  EXPECT_EQ(d.nodes[hand.children[3]].lines[0], "palm (inactive)");
  EXPECT_EQ(d.nodes[d.nodes[0].children[0]].lines[0], "pose not given");
  const render::TreePanelNode& vf1 = d.nodes[hand.children[2]];
  EXPECT_THAT(Titles(d, vf1.children), ElementsAre("FINGER2", "FINGER3"));
  EXPECT_EQ(d.nodes[vf1.children[0]].lines[1], "S0 S1 S2 \xE2\x97\x8B\xE2\x97\x8B\xE2\x97\x8F");  // fingertip only
  EXPECT_EQ(d.nodes[hand.children[0]].lines[2], "strength 1.000");
  // A short name stays on one line: HAND = name, C_eff, code, kind.
  EXPECT_EQ(hand.lines.size(), 4u);
  EXPECT_EQ(hand.lines[0], "TRIPOD GRASP");
  EXPECT_EQ(hand.lines[3], "precision \xC2\xB7 non-volar");
}

// With joint angles and a wrist pose the finger nodes show flexion and WRIST the pose.
TEST(GraspHierarchyPanelTest, HandStateLines) {
  const GraspReport& r = Power();
  const HandModel model = HandModel::Make({});
  HandJoints q = HandJoints::Zero();
  q[kIndexMcp] = DegToRad(22.3);
  q[kIndexPip] = DegToRad(42.6);
  q[kIndexDip] = DegToRad(11.0);
  q[kIndexAbd] = DegToRad(-0.3);
  GraspHierarchyHandState state;
  state.q = q;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(DegToRad(-34.2), Eigen::Vector3d::UnitY()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.058, -0.0151, -0.0637);
  state.X_WH = X;
  state.model = &model;
  const render::TreePanelData d =
      MakeGraspHierarchyTreeData(MakeGraspHierarchy(r.web, r.mapping.best, r.classification, r.oppositions, state));
  const render::TreePanelNode& wrist = d.nodes[d.nodes[0].children[0]];
  EXPECT_THAT(wrist.lines, ElementsAre("(5.8 -1.5 -6.4) cm", "roll 0.0\xC2\xB0 pitch -34.2\xC2\xB0 yaw 0.0\xC2\xB0"));
  const render::TreePanelNode& hand = d.nodes[d.nodes[0].children[1]];
  const render::TreePanelNode& index = d.nodes[d.nodes[hand.children[5]].children[0]];
  EXPECT_EQ(index.title, "FINGER2");
  EXPECT_THAT(index.lines, ElementsAre("index (active)", "S0 S1 S2 \xE2\x97\x8F\xE2\x97\x8F\xE2\x97\x8F",
                                       "abduct -0.3\xC2\xB0", "flex 22 43 11\xC2\xB0"));
}

TEST(GraspHierarchyPanelTest, TextIsTheSchemaUnderAHeading) {
  const std::string s = FormatGraspHierarchyText(Power());
  EXPECT_THAT(s, StartsWith("Grasp abstraction hierarchy (Kang \xC2\xA7" "5.8): power_cylinder_thumb_abducted.json; "
                            "lengths in cm, angles in degrees\n{{ WRIST+HAND\n"));
  EXPECT_THAT(s, HasSubstr("     GRASP: \"TYPE 2 'COAL-HAMMER' CYLINDRICAL GRASP\"\n"));
  EXPECT_THAT(s, HasSubstr("    {{ VF0\n       MEMBER-OF: OPP0 OPP1 HAND\n       HAS-MEMBER: VOLAR\n"));
  EXPECT_THAT(s, HasSubstr("    {{ VOLAR\n       MEMBER-OF: VF0 HAND\n       CONTACT-LOCATION: (0.00 -3.30 0.00) ; in cm\n"));
  EXPECT_THAT(s, HasSubstr("       ABDUCT-ANGLE: 32.0 ; in degrees\n"));
}

TEST(GraspHierarchyPanelGoldenTest, PowerGraspTree) {
  static std::unique_ptr<render::PanelRenderer> r = render::PanelRenderer::Make();
  const render::TreePanelData d =
      MakeGraspHierarchyTreeData(MakeGraspHierarchy(Power()), "Grasp abstraction hierarchy \xE2\x80\x94 power_cylinder_thumb_abducted");
  testing::ExpectMatchesGolden(r->RenderTree(d, {1300, 540, 1}), "grasp_hierarchy_tree");
}

}  // namespace
}  // namespace pbd
