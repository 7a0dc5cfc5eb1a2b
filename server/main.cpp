// bopbop: one executable, subcommands (api.md). Exit 0 done, 2 bad arguments, 3 infeasible gait.
#include "cli.hpp"
#include "commands.hpp"

#include <cstdio>
#include <iostream>

namespace {

void print_usage(std::ostream& out) {
  out << "usage: bopbop COMMAND [flags]\n\ncommands:\n";
  for (const bopbop::CommandEntry& c : bopbop::commands())
    out << "  " << c.command.name << std::string(10 - c.command.name.size(), ' ') << c.command.summary << "\n";
  out << "\n`bopbop COMMAND --help` lists a command's flags with their units and defaults.\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    print_usage(argc < 2 ? std::cerr : std::cout);
    return argc < 2 ? 2 : 0;
  }
  const std::string name = argv[1];
  for (const bopbop::CommandEntry& c : bopbop::commands()) {
    if (c.command.name != name) continue;
    try {
      const bopbop::cli::Arguments args(c.command, std::vector<std::string>(argv + 2, argv + argc));
      if (args.help()) {
        std::cout << bopbop::cli::help_text(c.command);
        return 0;
      }
      return c.run(args);
    } catch (const bopbop::cli::UsageError& e) {
      std::cerr << "bopbop " << name << ": " << e.what() << "\n";
      return 2;
    }
  }
  std::cerr << "bopbop: unknown command '" << name << "'\n";
  print_usage(std::cerr);
  return 2;
}
