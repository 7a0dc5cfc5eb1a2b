#include "commands.hpp"

#include "serve.hpp"
#include "solution_io.hpp"
#include "sweep_runner.hpp"
#include "urdf.hpp"

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <sstream>

#ifndef BOPBOP_DEFAULT_MODELS
#define BOPBOP_DEFAULT_MODELS "models"
#endif

namespace bopbop {

namespace {

using cli::Arguments;
using cli::Flag;
using cli::UsageError;

const Flag kModelsFlag{"models", "DIR", "folder with bopbop.urdf and the human gait data", BOPBOP_DEFAULT_MODELS};
const Flag kZmpFlag{"zmp", "FILE.json", "ZMP schedule: a JSON array of {until, x, y} (phase, m, m)",
                    "the paper's table"};
// "what (from to to)", from the engine's own range, so that --help never disagrees with it.
std::string ranged(const std::string& what, const Range& r) {
  std::ostringstream out;
  out << what << " (" << r.min << " to " << r.max << ")";
  return out.str();
}

const Flag kRateFlag{"rate", "HZ", ranged("samples per second of each solution", SolveOptions::kRate), "250"};
const std::string kPeriodHelp = ranged("step period, seconds", GaitParameters::kPeriod);
const std::string kLengthHelp = ranged("step length, metres", GaitParameters::kLength);
const Flag kOutFlag{"out", "FILE", "write there instead of standard output", ""};

}  // namespace

Robot load_robot_flag(const Arguments& args) {
  try {
    return load_robot(args.text("models"));
  } catch (const std::exception& e) {
    throw UsageError(e.what());
  }
}

namespace {

// The gait of the flags: the paper's reference gait with the given fields replaced.
GaitParameters gait_from_flags(const Arguments& args, bool period_is_range, bool length_is_range) {
  GaitParameters gait;
  if (!period_is_range && args.has("period")) gait.step_period = args.number("period", -1e9, 1e9, "s");
  if (!length_is_range && args.has("length")) gait.step_length = args.number("length", -1e9, 1e9, "m");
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

// Standard output, or the --out file.
class Output {
 public:
  explicit Output(const Arguments& args) {
    if (!args.has("out")) return;
    file_.open(args.text("out"));
    if (!file_) throw UsageError("--out: cannot write " + args.text("out"));
  }
  std::ostream& stream() { return file_.is_open() ? file_ : std::cout; }

 private:
  std::ofstream file_;
};

void print_summary(const Solution& sol, std::ostream& out) {
  const Summary& s = sol.summary;
  const double deg = 180.0 / M_PI;
  out << std::fixed << std::setprecision(3);
  out << "BopBop periodic gait: step period " << sol.gait.step_period << " s, step length " << sol.gait.step_length
      << " m (support foot " << side_name(sol.support) << ")\n";
  out << std::setprecision(2) << std::scientific;
  out << "  converged          " << (s.converged ? "yes" : "no") << " in " << s.iterations << " Newton iterations, residual "
      << s.residual << " (tolerance 1e-9)\n";
  out << std::fixed << std::setprecision(3);
  out << "  mean power         " << s.mean_power << " W required (sum |P_i qd_i|), peak " << s.peak_power << " W\n";
  out << "  positive-work power " << s.mean_positive_power << " W, signed " << s.mean_signed_power << " W\n";
  out << "  energy             " << s.energy_per_step << " J per step, " << s.energy_per_metre << " J/m\n";
  out << std::setprecision(1);
  out << "  trunk              pitch mean " << s.trunk_pitch_mean * deg << " deg, max " << s.trunk_pitch_max * deg
      << " deg; roll max " << s.trunk_roll_max * deg << " deg; inclination mean " << s.trunk_inclination_mean * deg
      << " deg\n";
  out << std::setprecision(1);
  out << "  pen excursion      lateral " << s.pen_lateral_excursion * 1000 << " mm, fore-aft "
      << s.pen_forward_excursion * 1000 << " mm\n";
  out << std::setprecision(2) << std::scientific;
  out << "  ZMP check          recomputed from the motion within " << s.zmp_deviation_max << " m of the schedule\n";
  out << std::fixed << std::setprecision(2);
  out << "  solved in          " << s.solve_time * 1000 << " ms\n";
}

int run_solve(const Arguments& args) {
  const Robot robot = load_robot_flag(args);
  const GaitParameters gait = gait_from_flags(args, false, false);
  SolveOptions options;
  options.rate = args.number("rate", SolveOptions::kRate.min, SolveOptions::kRate.max, "Hz");
  const std::string format = args.text("format");
  if (format != "json" && format != "csv" && format != "summary")
    throw UsageError("--format must be json, csv or summary, got '" + format + "'");
  Output output(args);
  Solution sol;
  try {
    sol = solve_gait(robot.model, robot.human, gait, options);
  } catch (const ParameterError& e) {
    throw UsageError(e.what());
  } catch (const InfeasibleGait& e) {
    std::cerr << "bopbop solve: infeasible gait: " << e.what() << "\n";
    return kExitInfeasible;
  }
  if (format == "json") output.stream() << solution_to_json(sol, robot.model).dump() << "\n";
  else if (format == "csv") write_solution_csv(sol, robot.model, output.stream());
  else print_summary(sol, output.stream());
  return kExitOk;
}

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

constexpr std::size_t kMaxSweepPoints = 2000;

int run_sweep_command(const Arguments& args) {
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
    values = range_values(parameter, r[0], r[1], r[2], kMaxSweepPoints);
  } catch (const ParameterError& e) {
    throw UsageError(e.what());
  }
  SweepOptions options;
  options.rate = args.number("rate", SolveOptions::kRate.min, SolveOptions::kRate.max, "Hz");
  options.threads = args.integer("jobs", 0, 256);
  cli::ProgressBar bar;
  options.progress = [&bar](int done, int total) { bar(done, total); };
  Output output(args);
  const std::vector<SweepResult> results = run_sweep(robot, sweep_grid(base, parameter, values), options);
  std::ostream& out = output.stream();
  if (format == "json") {
    nlohmann::json list = nlohmann::json::array();
    for (const SweepResult& res : results) {
      nlohmann::json item = {{"gait", gait_to_json(res.gait)}};
      if (res.solution) item["summary"] = summary_to_json(res.solution->summary);
      else item["error"] = {{"code", res.error_code}, {"message", res.error_message}};
      list.push_back(item);
    }
    out << nlohmann::json{{"results", list}}.dump() << "\n";
  } else {
    out << "step_period,step_length,converged";
    for (const char* f : kSummaryFields) out << "," << f;
    out << ",error\n";
    for (const SweepResult& res : results) {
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
  return kExitOk;
}

}  // namespace

const std::vector<CommandEntry>& commands() {
  static const std::vector<CommandEntry> list = {
      {{"solve",
        "Solve one periodic gait (the paper's off-line stage) and write its samples and summary.",
        {{"period", "S", kPeriodHelp, "0.75"},
         {"length", "M", kLengthHelp, "0.204"},
         kZmpFlag,
         kRateFlag,
         {"format", "json|csv|summary", "output: the solution as JSON or CSV, or a readable summary", "json"},
         kOutFlag,
         kModelsFlag}},
       run_solve},
      {{"sweep",
        "Solve a grid of gaits on all cores: one of step period or step length over a range.",
        {{"period", "S or A:B:STEP", "step period, seconds, or a range of them", "0.75"},
         {"length", "M or A:B:STEP", "step length, metres, or a range of them", "0.204"},
         kZmpFlag,
         kRateFlag,
         {"format", "json|csv", "output format", "json"},
         {"jobs", "N", "worker threads, 0 for every core", "0"},
         kOutFlag,
         kModelsFlag}},
       run_sweep_command},
      {{"walk",
        "Walk the gait live (the online dynamics under the Director) and write every frame; exit 4 if it tips.",
        {{"steps", "N", "steps to walk (1 to 100000)", "4"},
         {"format", "csv|json", "csv: one row per frame; json: JSON Lines, the WebSocket's hello then state frames", "csv"},
         {"period", "S", kPeriodHelp, "0.75"},
         {"length", "M", kLengthHelp, "0.204"},
         kZmpFlag,
         {"rate-display", "HZ", "frames per simulated second (1 to 1000)", "60"},
         {"rate-motion", "HZ", "forward-dynamics steps per simulated second (200 to 20000)", "1000"},
         {"rate-world", "HZ", "BopBop World's cycles per simulated second (1 to 10000)", "100"},
         kOutFlag,
         kModelsFlag}},
       run_walk},
      {{"figures",
        "Reproduce the paper's Figures 4 to 7: both sweeps, their CSV and JSON, PNG and SVG plots (gnuplot).",
        {{"out", "DIR", "folder to write the figures into, created if missing (required)", ""},
         {"jobs", "N", "worker threads and gnuplot processes, 0 for every core", "0"},
         kModelsFlag}},
       run_figures_command},
      serve_command(),
  };
  return list;
}

}  // namespace bopbop
