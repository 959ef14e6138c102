#pragma once
// The translator's command of `pbd` (docs/cli.md "Robots"): `pbd plan` maps a session's grasps onto
// a robot hand and plans the arm's motion for review, before acceptance; `pbd emit --hand` writes
// the accepted plan as robot commands (workflow_commands.cc).

#include <CLI/CLI.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sessions/translation.h"

namespace pbd::app {

struct TranslatorCommands;

/// Adds `plan` to `app`; the returned object holds its parsed arguments.
std::shared_ptr<TranslatorCommands> AddTranslatorCommands(CLI::App* app);

/// Runs `plan` when it was given and returns its exit code (0 feasible, 4 infeasible), else -1.
int RunTranslatorCommand(const TranslatorCommands& commands);

/// The robot options of --arm, --hand, --arm-base ("x,y,z" in m; the base keeps W's axes) and
/// --mount. Throws InputError naming the option for a malformed base.
RobotSystemOptions MakeRobotSystemOptions(const std::string& arm, const std::string& hand, const std::string& arm_base,
                                          const std::string& mount);

/// The session robot targets of --robot (hands, comma-separated), --robot-arm, --arm-base and
/// --mount (the same arm, base and mount for every hand). Throws InputError like
/// MakeRobotSystemOptions.
std::vector<RobotTarget> MakeRobotTargets(const std::vector<std::string>& hands, const std::string& arm,
                                          const std::string& arm_base, const std::string& mount);

}  // namespace pbd::app
