// `bopbop sweep`: a grid of gaits over one parameter, solved on every core.
#include "subcommands.hpp"

#include "engine/solution_io.hpp"
#include "study/sweep_runner.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <optional>
#include <sstream>

namespace bopbop::cli {

namespace {

constexpr std::size_t kMaxSweepPoints = 2000;

// "A:B:STEP" into three numbers, or nothing when the text is a single value.
std::optional<std::array<double, 3>> parse_range(const Arguments& args, const std::string& flag) {
  const std::string t = args.text(flag);
  if (t.find(':') == std::string::npos) return std::nullopt;
  std::array<double, 3> r{};
  std::istringstream in(t);
  char c1 = 0, c2 = 0;
  if (!(in >> r[0] >> c1 >> r[1] >> c2 >> r[2]) || c1 != ':' || c2 != ':' || !in.eof())
    throw UsageError("--" + flag + " must be FROM:TO:STEP, got '" + t + "'");
  return r;
}

void write_json(const std::vector<study::SweepResult>& results, std::ostream& out) {
  nlohmann::json list = nlohmann::json::array();
  for (const study::SweepResult& res : results) {
    nlohmann::json item = {{"gait", gait_to_json(res.gait)}};
    if (res.solution)
      item["summary"] = summary_to_json(res.solution->summary);
    else
      item["error"] = {{"code", res.error_code}, {"message", res.error_message}};
    list.push_back(item);
  }
  out << nlohmann::json{{"results", list}}.dump() << "\n";
}

void write_csv(const std::vector<study::SweepResult>& results, std::ostream& out) {
  out << "step_period,step_length,converged";
  for (const char* f : kSummaryFields) out << "," << f;
  out << ",error\n";
  for (const study::SweepResult& res : results) {
    out << res.gait.step_period << "," << res.gait.step_length << "," << (res.solution ? "true" : "false");
    if (res.solution) {
      out << ",";
      write_summary_csv_row(res.solution->summary, out);
      out << ",\n";
    } else {
      // the summary's columns empty, then the error: as many fields as the header
      out << std::string(kSummaryFields.size() + 1, ',') << "\"" << res.error_message << "\"\n";
    }
  }
}

int run_sweep(const Arguments& args) {
  const auto period = parse_range(args, "period"), length = parse_range(args, "length");
  if (period.has_value() == length.has_value())
    throw UsageError("give exactly one of --period A:B:STEP or --length A:B:STEP as the swept range");
  const std::string format = args.text("format");
  if (format != "json" && format != "csv") throw UsageError("--format must be json or csv, got '" + format + "'");
  const Robot robot = load_robot_flag(args);
  const GaitParameters base = gait_from_flags(args, period.has_value(), length.has_value());
  const std::string parameter = period ? "step_period" : "step_length";
  const auto& r = period ? *period : *length;
  std::vector<double> values;
  try {
    values = study::range_values(parameter, r[0], r[1], r[2], kMaxSweepPoints);
  } catch (const ParameterError& e) {
    throw UsageError(e.what());
  }
  study::SweepOptions options;
  options.rate = args.number("rate", SolveOptions::kRate, "Hz");
  options.threads = args.integer("jobs", 0, 256);
  ProgressBar bar;
  options.progress = [&bar](int done, int total) { bar(done, total); };
  Output output(args);
  const std::vector<study::SweepResult> results =
      study::run_sweep(robot, study::sweep_grid(base, parameter, values), options);
  if (format == "json")
    write_json(results, output.stream());
  else
    write_csv(results, output.stream());
  return kExitOk;
}

}  // namespace

SubcommandEntry sweep_subcommand() {
  return {{"sweep",
           "Solve a grid of gaits on all cores: one of step period or step length over a range.",
           {{"period", "S or A:B:STEP", "step period, seconds, or a range of them", "0.75"},
            {"length", "M or A:B:STEP", "step length, metres, or a range of them", "0.204"},
            kZmpFlag,
            kRateFlag,
            {"format", "json|csv", "output format", "json"},
            {"jobs", "N", "worker threads, 0 for every core", "0"},
            kOutFlag,
            kModelsFlag}},
          run_sweep};
}

}  // namespace bopbop::cli
