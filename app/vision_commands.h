#pragma once
// `pbd calibrate` and `pbd stereo` (docs/cli.md "Cameras", docs/stereo.md): range data from a rig of
// cameras (Kang §3.2, Appendix C).

#include <CLI/CLI.hpp>

#include <memory>

namespace pbd::app {

struct VisionCommands;

/// Adds `calibrate` and `stereo` to `app`; the returned object holds their parsed arguments.
std::shared_ptr<VisionCommands> AddVisionCommands(CLI::App* app);

/// Runs the command that was given and returns its exit code, else -1.
int RunVisionCommand(const VisionCommands& commands);

}  // namespace pbd::app
