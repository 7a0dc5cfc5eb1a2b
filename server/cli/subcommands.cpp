#include "subcommands.hpp"

#include "engine/solution_io.hpp"

#include <nlohmann/json.hpp>

#include <fstream>
#include <iostream>
#include <sstream>

#ifndef BOPBOP_DEFAULT_MODELS
#define BOPBOP_DEFAULT_MODELS "models"
#endif

namespace bopbop::cli {

std::string ranged(const std::string& what, const Range& range) {
  std::ostringstream out;
  out << what << " (" << range.min << " to " << range.max << ")";
  return out.str();
}

const Flag kModelsFlag{"models", "DIR", "folder with bopbop.urdf, Winter's table and the human gait data",
                       BOPBOP_DEFAULT_MODELS};
const Flag kBodyFlag{"body", "KEY=VALUE,...",
                     "a body of Winter's proportions instead of bopbop.urdf: height (m), mass (kg), hip_width, "
                     "foot_length, foot_width (m), trunk_mass_share (of the mass); unset ones scale with the height",
                     "the reference body"};
const Flag kUrdfFlag{"urdf", "FILE",
                     "your own URDF of BopBop's shape (eight joints, a pen link) instead of bopbop.urdf", ""};
const Flag kZmpFlag{"zmp", "FILE.json", "ZMP schedule: a JSON array of {until, x, y} (phase, m, m)",
                    "the paper's table"};
const Flag kRateFlag{"rate", "HZ", ranged("samples per second of each solution", SolveOptions::kRate), "250"};
const Flag kOutFlag{"out", "FILE", "write there instead of standard output", ""};
const std::string kPeriodHelp = ranged("step period, seconds", GaitParameters::kPeriod);
const std::string kLengthHelp = ranged("step length, metres", GaitParameters::kLength);

const std::vector<SubcommandEntry>& subcommands() {
  static const std::vector<SubcommandEntry> list = {solve_subcommand(), sweep_subcommand(),   optimize_subcommand(),
                                                    walk_subcommand(),  figures_subcommand(), serve_subcommand(),
                                                    body_subcommand()};
  return list;
}

BodyParameters body_flag(const Arguments& args) {
  if (!args.has("body")) return {};
  nlohmann::json fields = nlohmann::json::object();
  std::istringstream list(args.text("body"));
  for (std::string pair; std::getline(list, pair, ',');) {
    const std::size_t equals = pair.find('=');
    const std::optional<double> value =
        equals == std::string::npos ? std::nullopt : parse_number(std::string_view(pair).substr(equals + 1));
    if (!value)
      throw UsageError("--body takes KEY=NUMBER pairs separated by commas (height=1.6,mass=60), got '" + pair + "'");
    fields[pair.substr(0, equals)] = *value;
  }
  try {
    return body_from_json(fields);
  } catch (const ParameterError& e) {
    throw UsageError("--body: " + std::string(e.what()));
  }
}

Robot load_robot_flag(const Arguments& args) {
  if (args.has("body") && args.has("urdf")) throw UsageError("--body and --urdf: give one body, not both");
  const BodyParameters body = body_flag(args);
  try {
    if (args.has("urdf")) return robot_from_urdf(args.text("models"), args.text("urdf"));
    if (args.has("body")) return make_robot(args.text("models"), body);
    return load_robot(args.text("models"));
  } catch (const ParameterError& e) {
    throw UsageError("--body: " + std::string(e.what()));
  } catch (const std::exception& e) {
    throw UsageError(e.what());
  }
}

GaitParameters gait_from_flags(const Arguments& args, bool period_is_range, bool length_is_range) {
  constexpr Range kAnyNumber{-1e9, 1e9};  // the engine checks the range, with its own message
  GaitParameters gait;
  if (!period_is_range && args.has("period")) gait.step_period = args.number("period", kAnyNumber, "s");
  if (!length_is_range && args.has("length")) gait.step_length = args.number("length", kAnyNumber, "m");
  if (args.has("zmp")) {
    std::ifstream in(args.text("zmp"));
    if (!in) throw UsageError("--zmp: cannot read " + args.text("zmp"));
    try {
      gait.zmp_schedule = gait_from_json({{"zmp_schedule", nlohmann::json::parse(in)}}).zmp_schedule;
    } catch (const nlohmann::json::exception& e) {
      throw UsageError("--zmp: " + args.text("zmp") + " is not JSON: " + e.what());
    } catch (const ParameterError& e) {
      throw UsageError("--zmp: " + std::string(e.what()));
    }
  }
  return gait;
}

Output::Output(const Arguments& args) {
  if (!args.has("out")) return;
  file_.open(args.text("out"));
  if (!file_) throw UsageError("--out: cannot write " + args.text("out"));
}

std::ostream& Output::stream() { return file_.is_open() ? file_ : std::cout; }

}  // namespace bopbop::cli
