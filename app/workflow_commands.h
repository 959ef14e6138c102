#pragma once
// The operator-verification commands of `pbd` (docs/cli.md "Sessions"): analyze, refresh, review,
// override, accept, reject, emit, diff, batch. Each is added to the CLI by AddWorkflowCommands and
// run by RunWorkflowCommand after parsing.

#include <CLI/CLI.hpp>

#include <memory>

namespace pbd::app {

struct WorkflowCommands;

/// Adds the commands to `app`; the returned object holds their parsed arguments.
std::shared_ptr<WorkflowCommands> AddWorkflowCommands(CLI::App* app);

/// Runs the parsed command and returns its exit code, or -1 when none of these was given.
/// Throws what the sessions layer throws (InputError for bad input).
int RunWorkflowCommand(const WorkflowCommands& commands);

}  // namespace pbd::app
