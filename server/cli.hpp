#pragma once
// Command-line flags of the bopbop subcommands: declared once with unit and default, so that
// --help and the parser never disagree. A bad flag is a UsageError (exit 2, one line).
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace bopbop::cli {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Flag {
  std::string name;         // without the leading --
  std::string value;        // what it takes, with its unit ("S (seconds)"); empty for a switch
  std::string help;
  std::string default_value;  // shown in --help; empty: none
};

struct Command {
  std::string name, summary;
  std::vector<Flag> flags;
};

class Arguments {
 public:
  Arguments(const Command& command, const std::vector<std::string>& args);  // throws UsageError
  bool help() const { return help_; }
  bool has(const std::string& name) const { return values_.count(name) > 0; }
  std::string text(const std::string& name) const;                 // the value, or the default
  double number(const std::string& name, double min, double max, const std::string& unit) const;
  int integer(const std::string& name, int min, int max) const;

 private:
  const Command& command_;
  std::map<std::string, std::string> values_;
  bool help_ = false;
};

std::string help_text(const Command& command);

}  // namespace bopbop::cli
