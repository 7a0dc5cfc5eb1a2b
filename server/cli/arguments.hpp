#pragma once
// Command-line flags of the bopbop subcommands: declared once with unit and default, so that
// --help and the parser never disagree. A bad flag is a UsageError (exit 2, one line).
#include "engine/errors.hpp"

#include <map>
#include <mutex>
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
  std::string name;   // without the leading --
  std::string value;  // what it takes, with its unit ("S (seconds)"); empty for a switch
  std::string help;
  std::string default_value;  // shown in --help; empty: none
};

struct Subcommand {
  std::string name, summary;
  std::vector<Flag> flags;
};

class Arguments {
 public:
  Arguments(const Subcommand& command, const std::vector<std::string>& args);  // throws UsageError
  bool help() const { return help_; }
  bool has(const std::string& name) const { return values_.count(name) > 0; }
  std::string text(const std::string& name) const;  // the value, or the default
  /// The value as a number inside `range`: UsageError "--name must be a number between ..." otherwise.
  double number(const std::string& name, const Range& range, const std::string& unit) const;
  int integer(const std::string& name, int min, int max) const;

 private:
  const Subcommand& command_;
  std::map<std::string, std::string> values_;
  bool help_ = false;
};

std::string help_text(const Subcommand& command);

/// A bar over the gaits of a sweep on standard error, drawn only when that is a terminal (logs
/// and pipes get the results alone). Callable from the sweep's worker threads.
class ProgressBar {
 public:
  explicit ProgressBar(std::string label = "");
  void operator()(int done, int total);

 private:
  std::string label_;
  bool enabled_;
  std::mutex mutex_;
};

}  // namespace bopbop::cli
