// bopbop: one executable, subcommands (docs/api.md, "The command line"). Exit statuses
// (subcommands.hpp): 0 done, 1 the tools or the disk failed (`bopbop figures`), 2 bad arguments,
// 3 infeasible gait, 4 the robot tipped (`bopbop walk`).
#include "arguments.hpp"
#include "subcommands.hpp"

#include <iostream>

namespace {

using namespace bopbop::cli;

void print_usage(std::ostream& out) {
  out << "usage: bopbop COMMAND [flags]\n\ncommands:\n";
  for (const SubcommandEntry& c : subcommands())
    out << "  " << c.command.name << std::string(10 - c.command.name.size(), ' ') << c.command.summary << "\n";
  out << "\n`bopbop COMMAND --help` lists a command's flags with their units and defaults.\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    print_usage(argc < 2 ? std::cerr : std::cout);
    return argc < 2 ? kExitUsage : kExitOk;
  }
  const std::string name = argv[1];
  for (const SubcommandEntry& c : subcommands()) {
    if (c.command.name != name) continue;
    try {
      const Arguments args(c.command, std::vector<std::string>(argv + 2, argv + argc));
      if (args.help()) {
        std::cout << help_text(c.command);
        return kExitOk;
      }
      return c.run(args);
    } catch (const UsageError& e) {
      std::cerr << "bopbop " << name << ": " << e.what() << "\n";
      return kExitUsage;
    }
  }
  std::cerr << "bopbop: unknown command '" << name << "'\n";
  print_usage(std::cerr);
  return kExitUsage;
}
