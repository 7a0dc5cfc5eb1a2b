#pragma once
// The subcommands of bopbop, each a flag table and a function.
#include "cli.hpp"

#include <functional>
#include <vector>

namespace bopbop {

struct CommandEntry {
  cli::Command command;
  std::function<int(const cli::Arguments&)> run;
};

const std::vector<CommandEntry>& commands();

// Exit statuses (api.md).
constexpr int kExitOk = 0, kExitUsage = 2, kExitInfeasible = 3;

}  // namespace bopbop
