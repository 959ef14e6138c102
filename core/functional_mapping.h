#pragma once
// Kang §7.4 local functional mapping (Fig. 73): which robot fingers — or the robot palm — play each
// human virtual finger, guided by the hand's declared primary / secondary fingers (§7.4.1) and
// checked against the VFs' cohesive indices (§7.4.2). The rule, with the choices the thesis leaves
// open, is in docs/translator.md "Local functional mapping (§7.4)".

#include "core/robot_grasp.h"
#include "core/robot_model.h"
#include "core/virtual_finger.h"

namespace pbd {

/// Kang §7.4, Fig. 73. Rules, in this order:
///  1. The VF holding the human palm (finger 0) is played by the robot palm (palm = true, no robot
///     finger); real fingers sharing that VF are played by the palm too (with a note).
///  2. The VF holding the thumb (finger 1) is played by every primary finger.
///  3. The other finger VFs, in the configuration's order, share the secondary fingers in
///     declaration order: contiguous groups, each VF at least one finger, the rest handed out one by
///     one to the VF with the most human fingers per robot finger so far (ties: the earlier VF), no
///     VF getting more robot fingers than it has human fingers (the thumb VF of rule 4: fingers
///     2–5); secondary fingers left over stay unused.
///     With fewer secondary fingers than such VFs (the parallel-jaw gripper's one secondary jaw),
///     VF k of v plays secondary finger ⌊k·m/v⌋ (VFs share it; note). With no secondary finger the
///     VF is played by no finger (note).
///  4. When the thumb VF is the only VF with fingers 2–5 in it (e.g. {(0)(12345)}) it also gets the
///     secondary fingers. When no VF holds the thumb: with ≥ 2 finger VFs the first plays the
///     primary fingers (note); with one, it gets the secondary fingers and the primaries stay unused.
///  5. §7.4.2 check: a secondary VF whose cohesive index exceeds the thumb VF's gives a note; the VF
///     composition is kept.
///  6. Robot fingers playing no VF are listed, ascending, in unused_fingers.
/// Throws InputError "functional mapping: virtual fingers <notation>: expected ..., got ..." for
/// 0 or more than 3 VFs, an empty VF, a finger outside 0..5 or in two VFs, or a cohesive index
/// outside [0, 1]; and "functional mapping: hand: expected at least one finger, got 0".
FunctionalMapping MapVirtualFingers(const RobotHandDeclaration& hand,
                                    const VirtualFingerConfiguration& config);

}  // namespace pbd
