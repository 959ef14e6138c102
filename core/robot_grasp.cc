#include "core/robot_grasp.h"

namespace pbd {

const char* RobotGraspKindName(RobotGraspKind kind) {
  switch (kind) {
    case RobotGraspKind::kPower:
      return "power";
    case RobotGraspKind::kPrecision:
      return "precision";
  }
  return "power";
}

}  // namespace pbd
