#pragma once
// The subcommands of bopbop, each a flag table and a function.
#include "cli.hpp"
#include "solver.hpp"

#include <functional>
#include <vector>

namespace bopbop {

struct CommandEntry {
  cli::Command command;
  std::function<int(const cli::Arguments&)> run;
};

const std::vector<CommandEntry>& commands();

// The robot of the --models flag, or a UsageError saying what is wrong with that folder.
Robot load_robot_flag(const cli::Arguments& args);

// `bopbop figures` (figures_command.cpp): the paper's Figures 4 to 7 as data and images.
int run_figures_command(const cli::Arguments& args);

// `bopbop walk` (walk.cpp): the live walk's frames, written without a browser.
int run_walk(const cli::Arguments& args);

// Exit statuses (api.md; kExitTipped: `bopbop walk` when the robot tips).
constexpr int kExitOk = 0, kExitUsage = 2, kExitInfeasible = 3, kExitTipped = 4;

}  // namespace bopbop
