// `bopbop figures`: the paper's section 4 (Figures 4 to 7) from one command. Solve both sweeps,
// write the data and the scripts, draw with gnuplot, then say what each claim comes to.
#include "subcommands.hpp"

#include "study/figure_files.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <mutex>

namespace bopbop::cli {

namespace {

using namespace study;

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// On a terminal: a bar over the gaits of both sweeps, then the drawing stage. Nothing otherwise,
// so that logs and pipes get only the results.
class FiguresProgress {
 public:
  FiguresProgress() : enabled_(isatty(STDERR_FILENO) != 0) {}
  void gaits(int done, int total) { bar_(done, total); }  // from the sweep's workers
  void stage(const std::string& what) {
    if (enabled_) std::fprintf(stderr, "%s\n", what.c_str());
  }

 private:
  ProgressBar bar_{"solving   "};
  bool enabled_;
};

// Before any work, so that a bad --out costs nothing.
std::string output_folder(const Arguments& args) {
  if (!args.has("out")) throw UsageError("--out DIR is required: the folder the figures are written to");
  std::string dir = args.text("out");
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error || !std::filesystem::is_directory(dir)) throw UsageError("--out: cannot create folder " + dir);
  return dir;
}

void print_claims(const std::vector<Claim>& claims, std::ostream& out) {
  out << "The paper's section 4 in BopBop (claims.csv; docs/results.md explains):\n";
  for (const Claim& c : claims) {
    out << "  Figure " << c.figure << ": " << verdict_name(c.verdict) << ". Paper: " << c.paper << ".\n";
    out << "            BopBop: " << c.bopbop << ".\n";
  }
}

void report_infeasible(const FigureStudy& study) {
  for (const SweepResult& r : study.infeasible)
    std::cerr << "bopbop figures: no gait at T = " << r.gait.step_period << " s, L = " << r.gait.step_length
              << " m, left out of the figures: " << r.error_message << "\n";
}

int run_figures(const Arguments& args) {
  const std::string dir = output_folder(args);
  const int jobs = args.integer("jobs", 0, 256);
  const Robot robot = load_robot_flag(args);
  FiguresProgress progress;

  const Clock::time_point start = Clock::now();
  FigureSettings settings = paper_figure_settings();
  settings.threads = jobs;
  settings.progress = [&progress](int done, int total) { progress.gaits(done, total); };
  const FigureStudy study = compute_figure_study(robot, settings);
  const double solve_seconds = seconds_since(start);
  report_infeasible(study);
  const std::vector<Claim> claims = read_claims(study);

  const Clock::time_point drawing = Clock::now();
  try {
    const FigureFiles files = write_figure_files(study, claims, robot.model, dir);
    progress.stage("drawing   Figures 4 to 7 with gnuplot (PNG and SVG)");
    const std::vector<std::string> images = draw_figures(dir, files.scripts, jobs);
    print_claims(claims, std::cout);
    std::printf("Solved %zu gaits in %.2f s; wrote %zu data files and scripts and drew %zu images in %.2f s, into %s\n",
                study.by_period.points.size() + study.by_length.points.size(), solve_seconds,
                files.data.size() + files.scripts.size(), images.size(), seconds_since(drawing), dir.c_str());
  } catch (const std::runtime_error& e) {
    std::cerr << "bopbop figures: " << e.what() << "\n";
    return kExitFailure;  // not a usage error nor an infeasible gait: the tools or the disk failed
  }
  return kExitOk;
}

}  // namespace

SubcommandEntry figures_subcommand() {
  return {{"figures",
           "Reproduce the paper's Figures 4 to 7: both sweeps, their CSV and JSON, PNG and SVG plots (gnuplot).",
           {{"out", "DIR", "folder to write the figures into, created if missing (required)", ""},
            {"jobs", "N", "worker threads and gnuplot processes, 0 for every core", "0"},
            kModelsFlag,
            kBodyFlag,
            kUrdfFlag}},
          run_figures};
}

}  // namespace bopbop::cli
