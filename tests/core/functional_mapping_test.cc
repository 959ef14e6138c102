// Kang §7.4, Fig. 73: the local functional mapping of human virtual fingers onto the Utah/MIT-layout
// (thumb + 3 fingers), Salisbury-layout (1 primary + 2 secondary) hands and a parallel-jaw gripper,
// with the thesis's grasp cases (§5.8.3, §8.5) and the documented rules for the cases it leaves open.
#include "core/functional_mapping.h"

#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"

namespace pbd {
namespace {

using ::testing::ElementsAre;
using ::testing::IsEmpty;

RobotHandDeclaration Hand(const std::vector<std::string>& names, int primaries) {
  RobotHandDeclaration hand;
  for (std::size_t i = 0; i < names.size(); ++i) {
    RobotFinger f;
    f.name = names[i];
    f.role = static_cast<int>(i) < primaries ? RobotFingerRole::kPrimary : RobotFingerRole::kSecondary;
    hand.fingers.push_back(f);
  }
  hand.palm_links = {0};
  return hand;
}
RobotHandDeclaration UtahMit() { return Hand({"thumb", "index", "middle", "ring"}, 1); }
RobotHandDeclaration Salisbury() { return Hand({"f1", "f2", "f3"}, 1); }
RobotHandDeclaration Gripper() { return Hand({"jaw_a", "jaw_b"}, 1); }

VirtualFingerConfiguration Config(const std::vector<std::vector<int>>& blocks, const std::vector<double>& c) {
  VirtualFingerConfiguration config;
  for (std::size_t i = 0; i < blocks.size(); ++i) config.vfs.push_back({blocks[i], c[i]});
  return config;
}

TEST(FunctionalMappingTest, PrismaticGraspOnFourFingerHand) {
  // §8.5 peg grasp {(1)(2345)}, C = 1, 0.745860.
  const FunctionalMapping m = MapVirtualFingers(UtahMit(), Config({{1}, {2, 3, 4, 5}}, {1.0, 0.745860}));
  ASSERT_EQ(m.assignments.size(), 2u);
  EXPECT_FALSE(m.assignments[0].palm);
  EXPECT_THAT(m.assignments[0].human_fingers, ElementsAre(1));
  EXPECT_THAT(m.assignments[0].robot_fingers, ElementsAre(0));
  EXPECT_THAT(m.assignments[1].robot_fingers, ElementsAre(1, 2, 3));
  EXPECT_DOUBLE_EQ(m.assignments[1].cohesive_index, 0.745860);
  EXPECT_THAT(m.unused_fingers, IsEmpty());
  EXPECT_THAT(m.notes, IsEmpty());
}

TEST(FunctionalMappingTest, PowerGraspWithPalm) {
  // Cylindrical power grasp {(0)(1)(2345)} (Fig. 76).
  const FunctionalMapping m = MapVirtualFingers(UtahMit(), Config({{0}, {1}, {2, 3, 4, 5}}, {1, 1, 0.8}));
  ASSERT_EQ(m.assignments.size(), 3u);
  EXPECT_TRUE(m.assignments[0].palm);
  EXPECT_THAT(m.assignments[0].robot_fingers, IsEmpty());
  EXPECT_THAT(m.assignments[1].robot_fingers, ElementsAre(0));
  EXPECT_THAT(m.assignments[2].robot_fingers, ElementsAre(1, 2, 3));
  EXPECT_THAT(m.unused_fingers, IsEmpty());

  const FunctionalMapping s = MapVirtualFingers(Salisbury(), Config({{0}, {1}, {2, 3, 4, 5}}, {1, 1, 0.8}));
  EXPECT_TRUE(s.assignments[0].palm);
  EXPECT_THAT(s.assignments[1].robot_fingers, ElementsAre(0));
  EXPECT_THAT(s.assignments[2].robot_fingers, ElementsAre(1, 2));
}

TEST(FunctionalMappingTest, ThreeFingerGraspOntoThreeFingerHand) {
  // Tripod {(1)(2)(3)}: one robot finger per VF.
  const FunctionalMapping m = MapVirtualFingers(Salisbury(), Config({{1}, {2}, {3}}, {1, 1, 1}));
  EXPECT_THAT(m.assignments[0].robot_fingers, ElementsAre(0));
  EXPECT_THAT(m.assignments[1].robot_fingers, ElementsAre(1));
  EXPECT_THAT(m.assignments[2].robot_fingers, ElementsAre(2));
  EXPECT_THAT(m.unused_fingers, IsEmpty());
  // The same on the 4-finger hand leaves the ring finger unused.
  const FunctionalMapping u = MapVirtualFingers(UtahMit(), Config({{1}, {2}, {3}}, {1, 1, 1}));
  EXPECT_THAT(u.assignments[1].robot_fingers, ElementsAre(1));
  EXPECT_THAT(u.assignments[2].robot_fingers, ElementsAre(2));
  EXPECT_THAT(u.unused_fingers, ElementsAre(3));
  // No VF gets more robot fingers than it has human fingers: {(1)(23)} leaves the ring unused.
  const FunctionalMapping w = MapVirtualFingers(UtahMit(), Config({{1}, {2, 3}}, {1, 0.9}));
  EXPECT_THAT(w.assignments[1].robot_fingers, ElementsAre(1, 2));
  EXPECT_THAT(w.unused_fingers, ElementsAre(3));
}

TEST(FunctionalMappingTest, ReceptacleDiscGrasp) {
  // §8.5 receptacle: thesis printout {0}{1}{2 3} numbers the thumb 0; in Chapter 5 numbering
  // {(1)(2)(34)}, C = 1, 1, 0.696217. The larger VF gets the extra secondary finger.
  const VirtualFingerConfiguration c = Config({{1}, {2}, {3, 4}}, {1, 1, 0.696217});
  const FunctionalMapping m = MapVirtualFingers(UtahMit(), c);
  EXPECT_THAT(m.assignments[0].robot_fingers, ElementsAre(0));
  EXPECT_THAT(m.assignments[1].robot_fingers, ElementsAre(1));
  EXPECT_THAT(m.assignments[2].robot_fingers, ElementsAre(2, 3));
  EXPECT_THAT(m.notes, IsEmpty());
  const FunctionalMapping s = MapVirtualFingers(Salisbury(), c);
  EXPECT_THAT(s.assignments[1].robot_fingers, ElementsAre(1));
  EXPECT_THAT(s.assignments[2].robot_fingers, ElementsAre(2));
  // Two VFs on one secondary jaw: they share it.
  const FunctionalMapping g = MapVirtualFingers(Gripper(), c);
  EXPECT_THAT(g.assignments[0].robot_fingers, ElementsAre(0));
  EXPECT_THAT(g.assignments[1].robot_fingers, ElementsAre(1));
  EXPECT_THAT(g.assignments[2].robot_fingers, ElementsAre(1));
  EXPECT_THAT(g.notes, ElementsAre("VFs (2) and (34) share secondary finger 'jaw_b'"));
}

TEST(FunctionalMappingTest, GripperCases) {
  const FunctionalMapping a = MapVirtualFingers(Gripper(), Config({{1}, {2, 3, 4, 5}}, {1, 0.7}));
  EXPECT_THAT(a.assignments[0].robot_fingers, ElementsAre(0));  // primary jaw ↔ thumb VF
  EXPECT_THAT(a.assignments[1].robot_fingers, ElementsAre(1));  // secondary jaw ↔ opposing VF
  EXPECT_THAT(a.unused_fingers, IsEmpty());
  const FunctionalMapping b = MapVirtualFingers(Gripper(), Config({{0}, {1}, {2, 3, 4, 5}}, {1, 1, 0.7}));
  EXPECT_TRUE(b.assignments[0].palm);
  EXPECT_THAT(b.assignments[1].robot_fingers, ElementsAre(0));
  EXPECT_THAT(b.assignments[2].robot_fingers, ElementsAre(1));
  // Three-finger grasp on a gripper with two primaries and no secondary finger.
  const FunctionalMapping c = MapVirtualFingers(Hand({"a", "b"}, 2), Config({{1}, {2, 3}}, {1, 0.9}));
  EXPECT_THAT(c.assignments[0].robot_fingers, ElementsAre(0, 1));
  EXPECT_THAT(c.assignments[1].robot_fingers, IsEmpty());
  EXPECT_THAT(c.notes, ElementsAre("the hand has no secondary finger for VF (23)"));
}

TEST(FunctionalMappingTest, ThumbWithTheFingersAndNoThumb) {
  // {(0)(12345)}: the thumb VF is the only finger VF, it gets every finger.
  const FunctionalMapping a = MapVirtualFingers(UtahMit(), Config({{0}, {1, 2, 3, 4, 5}}, {1, 0.6}));
  EXPECT_THAT(a.assignments[1].robot_fingers, ElementsAre(0, 1, 2, 3));
  // {(0)(2345)} (type 1 coal-hammer, thumb off the object): primaries unused.
  const FunctionalMapping b = MapVirtualFingers(UtahMit(), Config({{0}, {2, 3, 4, 5}}, {1, 0.6}));
  EXPECT_THAT(b.assignments[1].robot_fingers, ElementsAre(1, 2, 3));
  EXPECT_THAT(b.unused_fingers, ElementsAre(0));
  // {(2)(345)}: no thumb VF, the first finger VF plays the primary finger.
  const FunctionalMapping c = MapVirtualFingers(UtahMit(), Config({{2}, {3, 4, 5}}, {1, 0.6}));
  EXPECT_THAT(c.assignments[0].robot_fingers, ElementsAre(0));
  EXPECT_THAT(c.assignments[1].robot_fingers, ElementsAre(1, 2, 3));
  EXPECT_THAT(c.notes, ElementsAre("no VF holds the thumb: VF (2) plays the primary finger(s)"));
  // Palm and thumb in one VF: the palm plays it.
  const FunctionalMapping d = MapVirtualFingers(UtahMit(), Config({{0, 1}, {2, 3, 4, 5}}, {0.5, 0.6}));
  EXPECT_TRUE(d.assignments[0].palm);
  EXPECT_THAT(d.assignments[0].robot_fingers, IsEmpty());
  EXPECT_THAT(d.assignments[1].robot_fingers, ElementsAre(1, 2, 3));
  EXPECT_THAT(d.unused_fingers, ElementsAre(0));
  EXPECT_THAT(d.notes, ElementsAre("VF (01) holds the palm and fingers: played by the robot palm alone"));
}

TEST(FunctionalMappingTest, CohesiveIndexCheck) {
  // §7.4.2: the secondary VF normally coheres less than the primary one; here not: a note.
  const FunctionalMapping m = MapVirtualFingers(UtahMit(), Config({{1, 2}, {3, 4, 5}}, {0.55, 0.9}));
  EXPECT_THAT(m.assignments[0].robot_fingers, ElementsAre(0));
  EXPECT_THAT(m.assignments[1].robot_fingers, ElementsAre(1, 2, 3));
  EXPECT_THAT(
      m.notes,
      ElementsAre("secondary VF (345) cohesive index 0.9 > primary VF (12) 0.55: kept the VF composition"));
}

TEST(FunctionalMappingTest, BadInput) {
  const auto message = [](const VirtualFingerConfiguration& c) {
    try {
      MapVirtualFingers(UtahMit(), c);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(Config({}, {})),
            "functional mapping: virtual fingers {}: expected 1 to 3 virtual fingers, got 0");
  EXPECT_EQ(
      message(Config({{1}, {}}, {1, 1})),
      "functional mapping: virtual fingers {(1)()}: expected a non-empty virtual finger, got an empty one");
  EXPECT_EQ(message(Config({{1}, {6}}, {1, 1})),
            "functional mapping: virtual fingers {(1)(6)}: expected fingers 0 (palm) to 5 (little), got 6");
  EXPECT_EQ(message(Config({{1, 2}, {2}}, {1, 1})),
            "functional mapping: virtual fingers {(12)(2)}: expected each finger in one virtual finger, got "
            "finger 2 twice");
  EXPECT_EQ(message(Config({{1}, {2}}, {1, 1.5})),
            "functional mapping: virtual fingers {(1)(2)}: expected cohesive indices in [0, 1], got 1.5");
  EXPECT_THROW(MapVirtualFingers(RobotHandDeclaration{}, Config({{1}}, {1})), InputError);
}

}  // namespace
}  // namespace pbd
