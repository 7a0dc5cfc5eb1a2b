#include "arguments.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

namespace bopbop::cli {

namespace {
const Flag* find_flag(const Subcommand& c, const std::string& name) {
  for (const Flag& f : c.flags)
    if (f.name == name) return &f;
  return nullptr;
}
}  // namespace

Arguments::Arguments(const Subcommand& command, const std::vector<std::string>& args) : command_(command) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      help_ = true;
      continue;
    }
    if (a.rfind("--", 0) != 0)
      throw UsageError("unexpected argument '" + a + "' (see bopbop " + command.name + " --help)");
    std::string name = a.substr(2), value;
    const auto eq = name.find('=');
    if (eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    const Flag* flag = find_flag(command, name);
    if (!flag) throw UsageError("unknown flag --" + name + " for bopbop " + command.name + " (see --help)");
    if (flag->value.empty()) {
      values_[name] = "1";
      continue;
    }
    if (eq == std::string::npos) {
      if (i + 1 >= args.size()) throw UsageError("--" + name + " needs a value: " + flag->value);
      value = args[++i];
    }
    values_[name] = value;
  }
}

std::string Arguments::text(const std::string& name) const {
  const auto it = values_.find(name);
  if (it != values_.end()) return it->second;
  const Flag* flag = find_flag(command_, name);
  return flag ? flag->default_value : std::string();
}

double Arguments::number(const std::string& name, const Range& range, const std::string& unit) const {
  const std::string t = text(name);
  const std::optional<double> v = parse_number(t);
  if (!v || !range.contains(*v))
    throw UsageError("--" + name + " must be a number " + range_text(range, unit) + ", got '" + t + "'");
  return *v;
}

int Arguments::integer(const std::string& name, int min, int max) const {
  const double v = number(name, {static_cast<double>(min), static_cast<double>(max)}, "");
  if (v != std::floor(v)) throw UsageError("--" + name + " must be a whole number, got '" + text(name) + "'");
  return static_cast<int>(v);
}

ProgressBar::ProgressBar(std::string label) : label_(std::move(label)), enabled_(isatty(STDERR_FILENO) != 0) {}

void ProgressBar::operator()(int done, int total) {
  if (!enabled_ || total <= 0) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const int width = 40, filled = width * done / total;
  std::fprintf(stderr, "\r%s[%s%s] %d/%d gaits", label_.c_str(),
               std::string(static_cast<std::size_t>(filled), '#').c_str(),
               std::string(static_cast<std::size_t>(width - filled), '.').c_str(), done, total);
  if (done == total) std::fprintf(stderr, "\n");
}

std::string help_text(const Subcommand& command) {
  std::ostringstream out;
  out << "usage: bopbop " << command.name << " [flags]\n\n" << command.summary << "\n\nflags:\n";
  for (const Flag& f : command.flags) {
    std::string left = "  --" + f.name + (f.value.empty() ? "" : " " + f.value);
    out << left << std::string(left.size() < 30 ? 30 - left.size() : 1, ' ') << f.help;
    if (!f.default_value.empty()) out << " (default: " << f.default_value << ")";
    out << "\n";
  }
  out << "  --help                      this text\n";
  return out.str();
}

}  // namespace bopbop::cli
