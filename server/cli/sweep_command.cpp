// `bopbop sweep`: a grid of gaits, the product of one range or more (step period, step length, the
// ZMP schedule's points), solved on every core.
#include "subcommands.hpp"

#include "study/study_io.hpp"
#include "study/sweep_runner.hpp"

#include <nlohmann/json.hpp>

namespace bopbop::cli {

namespace {

constexpr std::size_t kMaxAxisPoints = 2000;       // values along one axis
constexpr std::size_t kMaxGridPoints = 1'000'000;  // gaits of the whole grid: about an hour on two cores

bool is_range(const Arguments& args, const std::string& flag) { return args.text(flag).find(':') != std::string::npos; }

// The axes in a fixed order: step_period, step_length, then the ZMP points' x, then their y, as listed.
std::vector<study::GridAxis> axes_from_flags(const Arguments& args) {
  std::vector<study::GridAxis> axes;
  if (is_range(args, "period"))
    axes.push_back(study::axis_from_text("step_period", args.text("period"), kMaxAxisPoints));
  if (is_range(args, "length"))
    axes.push_back(study::axis_from_text("step_length", args.text("length"), kMaxAxisPoints));
  for (const char coordinate : {'x', 'y'}) {
    const std::string flag = std::string("zmp-") + coordinate;
    if (!args.has(flag)) continue;
    for (study::GridAxis& axis : study::zmp_axes_from_text("--" + flag, coordinate, args.text(flag), kMaxAxisPoints))
      axes.push_back(std::move(axis));
  }
  return axes;
}

// The grid of the flags, its points checked against its base (segments it has, no axis twice, the size).
study::GaitGrid grid_from_flags(const Arguments& args) {
  study::GaitGrid grid;
  try {
    grid.axes = axes_from_flags(args);
  } catch (const ParameterError& e) {
    throw UsageError(e.what());
  }
  if (grid.axes.empty())
    throw UsageError(
        "give at least one swept range: --period A:B:STEP, --length A:B:STEP, --zmp-x or --zmp-y "
        "SEGMENT=A:B:STEP");
  std::size_t points = 1;
  for (const study::GridAxis& axis : grid.axes) points *= axis.values.size();
  if (points > kMaxGridPoints)
    throw UsageError("the grid has " + std::to_string(points) + " gaits, at most " + std::to_string(kMaxGridPoints) +
                     " are allowed");
  grid.base = gait_from_flags(args, is_range(args, "period"), is_range(args, "length"));
  return grid;
}

int run_sweep(const Arguments& args) {
  const std::string format = args.text("format");
  if (format != "json" && format != "csv") throw UsageError("--format must be json or csv, got '" + format + "'");
  const study::GaitGrid grid = grid_from_flags(args);
  std::vector<GaitParameters> gaits;
  try {
    gaits = study::grid_gaits(grid);
  } catch (const ParameterError& e) {
    throw UsageError(e.what());
  }
  const Robot robot = load_robot_flag(args);
  try {
    validate(grid.base, robot.model.sole);  // a bad value that is not swept refuses the whole grid
  } catch (const ParameterError& e) {
    throw UsageError(e.what());
  }
  study::SweepOptions options;
  options.rate = args.number("rate", SolveOptions::kRate, "Hz");
  options.threads = args.integer("jobs", 0, 256);
  ProgressBar bar;
  options.progress = [&bar](int done, int total) { bar(done, total); };
  Output output(args);
  const std::vector<study::SweepResult> results = study::run_sweep(robot, gaits, options);
  if (format == "json")
    output.stream() << study::sweep_json(grid.axes, results).dump() << "\n";
  else
    study::write_sweep_csv(grid.axes, results, output.stream());
  return kExitOk;
}

}  // namespace

SubcommandEntry sweep_subcommand() {
  return {{"sweep",
           "Solve a grid of gaits on all cores: the product of ranges of step period, step length, ZMP points.",
           {{"period", "S or A:B:STEP", "step period, seconds, or a range of them", "0.75"},
            {"length", "M or A:B:STEP", "step length, metres, or a range of them", "0.204"},
            {"zmp-x", "I=A:B:STEP[,...]", "x of ZMP segment I (from 0), metres, over a range; one per segment", ""},
            {"zmp-y", "I=A:B:STEP[,...]", "y of ZMP segment I (from 0), metres, over a range; one per segment", ""},
            kZmpFlag,
            kRateFlag,
            {"format", "json|csv", "output format", "json"},
            {"jobs", "N", "worker threads, 0 for every core", "0"},
            kOutFlag,
            kModelsFlag,
            kBodyFlag,
            kUrdfFlag}},
          run_sweep};
}

}  // namespace bopbop::cli
