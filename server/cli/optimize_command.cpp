// `bopbop optimize`: the cheapest gait, searched over the parameters named (study/gait_optimizer.hpp).
#include "subcommands.hpp"

#include "study/gait_optimizer.hpp"
#include "study/study_io.hpp"

#include <nlohmann/json.hpp>

#include <iomanip>
#include <iostream>
#include <sstream>

namespace bopbop::cli {

namespace {

// One item of --vary: PARAMETER, or PARAMETER=MIN:MAX (its unit).
study::SearchBound bound_from_text(const std::string& item, const Sole& sole) {
  const auto eq = item.find('=');
  try {
    study::SearchBound bound = study::full_bound(item.substr(0, eq), sole);
    if (eq == std::string::npos) return bound;
    const std::string range = item.substr(eq + 1);
    const auto colon = range.find(':');
    const auto min = parse_number(range.substr(0, colon));
    const auto max = colon == std::string::npos ? std::nullopt : parse_number(range.substr(colon + 1));
    if (!min || !max) throw UsageError("--vary: " + item + " must be PARAMETER or PARAMETER=MIN:MAX");
    bound.min = *min;
    bound.max = *max;
    return bound;
  } catch (const ParameterError& e) {
    throw UsageError("--vary: " + std::string(e.what()));
  }
}

study::OptimizeOptions optimize_options(const Arguments& args, const Sole& sole) {
  study::OptimizeOptions options;
  std::stringstream items(args.text("vary"));
  for (std::string item; std::getline(items, item, ',');) options.vary.push_back(bound_from_text(item, sole));
  try {
    options.criterion = study::criterion_from_name(args.text("criterion"));
  } catch (const ParameterError& e) {
    throw UsageError("--criterion: " + std::string(e.what()));
  }
  if (args.has("speed")) options.speed = args.number("speed", study::kSpeed, "m/s");
  const Range evaluations = study::OptimizeOptions::kMaxEvaluations;
  options.max_evaluations =
      args.integer("max-evaluations", static_cast<int>(evaluations.min), static_cast<int>(evaluations.max));
  options.tolerance = args.number("tolerance", study::OptimizeOptions::kTolerance, "");
  options.rate = args.number("rate", SolveOptions::kRate, "Hz");
  options.threads = args.integer("jobs", 0, 256);
  return options;
}

// "step_period 0.7234 s, zmp_schedule[1].x 0.0112 m"
std::string point_text(const study::OptimizeResult& r, const GaitParameters& gait) {
  std::ostringstream out;
  out << std::setprecision(5);
  for (std::size_t i = 0; i < r.bounds.size(); ++i) {
    const std::string& p = r.bounds[i].parameter;
    out << (i ? ", " : "") << p << " " << study::parameter_value(gait, p) << " " << study::parameter_unit(p);
  }
  if (r.speed) out << " (step_length " << gait.step_length << " m)";
  return out.str();
}

void print_summary(const study::OptimizeResult& r, std::ostream& out) {
  const char* unit = study::criterion_unit(r.criterion);
  out << std::fixed << std::setprecision(3);
  out << "BopBop cheapest gait: " << study::criterion_name(r.criterion) << " (" << unit << ")";
  if (r.speed) out << " at " << *r.speed << " m/s";
  out << "\n  search      " << r.evaluations << " solves (" << r.infeasible << " refused), " << r.path.size() - 1
      << " moves, stop: " << r.stop << " (final step " << std::setprecision(6) << r.step << " of each range)\n"
      << std::setprecision(3);
  out << "  optimum     " << r.value << " " << unit << "  " << point_text(r, r.optimum.gait) << "\n";
  out << "  start       " << r.start_value << " " << unit << "  " << point_text(r, r.start.gait) << "\n";
  if (r.reference)
    out << "  reference   " << r.reference_value << " " << unit << "  (the paper's gait, 0.75 s and 0.204 m): optimum "
        << std::setprecision(2) << 100.0 * (1.0 - r.value / r.reference_value) << " % lower\n";
}

int run_optimize(const Arguments& args) {
  const std::string format = args.text("format");
  if (format != "json" && format != "summary")
    throw UsageError("--format must be json or summary, got '" + format + "'");
  const Robot robot = load_robot_flag(args);
  const study::OptimizeOptions options = optimize_options(args, robot.model.sole);
  const GaitParameters start = gait_from_flags(args);
  Output output(args);
  study::OptimizeResult result;
  try {
    result = study::optimize_gait(robot, start, options);
  } catch (const ParameterError& e) {
    throw UsageError(e.what());
  } catch (const InfeasibleGait& e) {
    std::cerr << "bopbop optimize: infeasible gait: " << e.what() << "\n";
    return kExitInfeasible;
  }
  if (format == "json")
    output.stream() << study::optimization_json(result).dump() << "\n";
  else
    print_summary(result, output.stream());
  return kExitOk;
}

std::string criteria_text() {
  std::string text;
  for (const char* name : study::kCriterionNames) text += (text.empty() ? "" : "|") + std::string(name);
  return text;
}

}  // namespace

SubcommandEntry optimize_subcommand() {
  return {{"optimize",
           "Search the gait that minimises a criterion of its power, within bounds (compass search).",
           {{"vary", "P[=MIN:MAX][,...]",
             "parameters searched: step_period, step_length, zmp_schedule[I].x, zmp_schedule[I].y; bounds in s or m "
             "(default: the whole accepted range)",
             "step_period"},
            {"criterion", criteria_text(), "what is minimised (J/m or W)", "energy_per_metre"},
            {"speed", "V", ranged("walking speed L / T held fixed, m/s", study::kSpeed), "none"},
            {"period", "S", kPeriodHelp + ", the start", "0.75"},
            {"length", "M", kLengthHelp + ", the start", "0.204"},
            kZmpFlag,
            {"max-evaluations", "N", ranged("solves at most", study::OptimizeOptions::kMaxEvaluations), "1000"},
            {"tolerance", "F", ranged("final poll step, a fraction of each range", study::OptimizeOptions::kTolerance),
             "0.001"},
            kRateFlag,
            {"format", "json|summary", "output: the result as JSON, or a readable summary", "json"},
            {"jobs", "N", "worker threads, 0 for every core", "0"},
            kOutFlag,
            kModelsFlag,
            kBodyFlag,
            kUrdfFlag}},
          run_optimize};
}

}  // namespace bopbop::cli
