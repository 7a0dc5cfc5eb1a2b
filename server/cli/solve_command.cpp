// `bopbop solve`: one periodic gait, the paper's off-line stage, as JSON, CSV or a readable summary.
#include "subcommands.hpp"

#include "engine/solution_io.hpp"

#include <nlohmann/json.hpp>

#include <iomanip>
#include <iostream>

namespace bopbop::cli {

namespace {

void print_summary(const Solution& sol, std::ostream& out) {
  const Summary& s = sol.summary;
  const double deg = 180.0 / M_PI;
  out << std::fixed << std::setprecision(3);
  out << "BopBop periodic gait: step period " << sol.gait.step_period << " s, step length " << sol.gait.step_length
      << " m (support foot " << side_name(sol.support) << ")\n";
  out << std::setprecision(2) << std::scientific;
  out << "  converged          " << (s.converged ? "yes" : "no") << " in " << s.iterations
      << " Newton iterations, residual " << s.residual << " (tolerance 1e-9)\n";
  out << std::fixed << std::setprecision(3);
  out << "  mean power         " << s.mean_power << " W required (sum |P_i qd_i|), peak " << s.peak_power << " W\n";
  out << "  positive-work power " << s.mean_positive_power << " W, signed " << s.mean_signed_power << " W\n";
  out << "  energy             " << s.energy_per_step << " J per step, " << s.energy_per_metre << " J/m\n";
  out << std::setprecision(1);
  out << "  trunk              pitch mean " << s.trunk_pitch_mean * deg << " deg, max " << s.trunk_pitch_max * deg
      << " deg; roll max " << s.trunk_roll_max * deg << " deg; inclination mean " << s.trunk_inclination_mean * deg
      << " deg\n";
  out << "  pen excursion      lateral " << s.pen_lateral_excursion * 1000 << " mm, fore-aft "
      << s.pen_forward_excursion * 1000 << " mm\n";
  out << std::setprecision(2) << std::scientific;
  out << "  ZMP check          recomputed from the motion within " << s.zmp_deviation_max << " m of the schedule\n";
  out << std::fixed << std::setprecision(2);
  out << "  solved in          " << s.solve_time * 1000 << " ms\n";
}

int run_solve(const Arguments& args) {
  const Robot robot = load_robot_flag(args);
  const GaitParameters gait = gait_from_flags(args);
  SolveOptions options;
  options.rate = args.number("rate", SolveOptions::kRate, "Hz");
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
  if (format == "json")
    output.stream() << solution_to_json(sol, robot.model).dump() << "\n";
  else if (format == "csv")
    write_solution_csv(sol, robot.model, output.stream());
  else
    print_summary(sol, output.stream());
  return kExitOk;
}

}  // namespace

SubcommandEntry solve_subcommand() {
  return {{"solve",
           "Solve one periodic gait (the paper's off-line stage) and write its samples and summary.",
           {{"period", "S", kPeriodHelp, "0.75"},
            {"length", "M", kLengthHelp, "0.204"},
            kZmpFlag,
            kRateFlag,
            {"format", "json|csv|summary", "output: the solution as JSON or CSV, or a readable summary", "json"},
            kOutFlag,
            kModelsFlag,
            kBodyFlag,
            kUrdfFlag}},
          run_solve};
}

}  // namespace bopbop::cli
