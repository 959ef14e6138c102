// libFuzzer target: arbitrary bytes into the robot description parsers (docs/robots.md) from memory:
// the first byte picks URDF (even) or MJCF (odd), the rest is the text; meshes are not read. An
// InputError is the expected answer to bad input; anything else escaping, a crash or a sanitizer
// report is a finding. An accepted model must be a consistent tree whose forward kinematics at
// mid-posture is finite.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.h"
#include "core/robot_model.h"
#include "io/robot_description.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1 || size > 16384) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  pbd::RobotLoadOptions options;
  options.load_meshes = false;
  try {
    const pbd::RobotModel model = (data[0] % 2 == 0) ? pbd::ParseUrdf(text, "fuzz.urdf", "/nonexistent", options)
                                                     : pbd::ParseMjcf(text, "fuzz.xml", "/nonexistent", options);
    if (model.links().empty() || model.joints().size() + 1 != model.links().size()) __builtin_trap();
    for (size_t j = 0; j < model.joints().size(); ++j) {
      const pbd::RobotJoint& joint = model.joints()[j];
      if (joint.parent_link >= joint.child_link) __builtin_trap();  // topological order
    }
    const Eigen::VectorXd q = model.MidPositions();
    if (!model.WithinLimits(q)) __builtin_trap();
    // Forward kinematics must be finite for a model of sane size (limits and offsets < 1 km / rad).
    for (const pbd::RobotJoint& joint : model.joints()) {
      if (std::abs(joint.lower) > 1e3 || std::abs(joint.upper) > 1e3 || joint.X_PJ.translation().norm() > 1e3 ||
          joint.X_JC.translation().norm() > 1e3) {
        return 0;
      }
      if (joint.mimic && (std::abs(joint.mimic->multiplier) > 1e3 || std::abs(joint.mimic->offset) > 1e3)) return 0;
    }
    const auto X_WL = model.CalcLinkPoses(q);
    for (const Eigen::Isometry3d& X : X_WL) {
      if (!X.matrix().allFinite()) __builtin_trap();
    }
    const int last = static_cast<int>(model.links().size()) - 1;
    const auto J = model.CalcJacobian(X_WL, q, last, Eigen::Vector3d(0.01, 0, 0));
    if (!J.allFinite()) __builtin_trap();
  } catch (const pbd::InputError&) {
    return 0;
  }
  return 0;
}
