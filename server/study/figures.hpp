#pragma once
// The paper's section 4 (Pires & Lima, Figures 4 to 7): two sweeps around its reference gait
// (step length L = 0.204 m, step period T = 0.75 s, the paper's ZMP table), solved once, and what
// each claim of the section comes to in BopBop. The files `bopbop figures` writes from this
// study are in figure_files.hpp; the tests assert the trends on the same study.
#include "sweep_runner.hpp"

#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace bopbop::study {

/// What to sweep. The pen values are solved too (merged into the grids) so that every path drawn
/// is also a point of the curves.
struct FigureSettings {
  std::vector<double> periods;                        // s, at the reference step length (Figures 4 and 5)
  std::vector<double> lengths;                        // m, at the reference step period (Figures 6 and 7)
  std::vector<double> pen_periods;                    // s, the pen paths of Figure 4
  std::vector<double> pen_lengths;                    // m, the pen paths of Figure 6
  int threads = 0;                                    // 0: every core
  std::function<void(int done, int total)> progress;  // from the sweep's workers, any thread
};
/// Periods 0.5 to 1.2 s by 0.025 s; lengths 0.05 to 0.34 m by 0.01 m, and 0.204 m.
FigureSettings paper_figure_settings();

/// The pen at the top of the trunk at one sample of two consecutive steps, on the horizontal
/// plane of the walking frame: x forward from the first support foot's sole centre, y from the
/// walking line midway between the feet (+ to the robot's left).
struct PenPoint {
  double phase = 0;           // 0 to 2: the step (0 or 1) plus t / T
  double x = 0, y = 0;        // m
  double x_from_advance = 0;  // m, x less the uniform progression L * phase, about its mean: the fore-aft motion
};
struct PenPath {
  GaitParameters gait;
  std::vector<PenPoint> points;  // the solved step (right foot support), then its mirror image on the left foot
};

/// A solved gait of a sweep: its summary and the part of its energy the trunk's balance takes.
struct StudyPoint {
  GaitParameters gait;
  Summary summary;
  double waist_energy_per_metre = 0;  // J/m, of energy_per_metre: the two waist joints' |P_i q̇_i|
};

struct Sweep {
  std::vector<StudyPoint> points;  // the solved gaits, in increasing order of the swept parameter
  std::vector<PenPath> paths;      // at the pen values, same order
};

struct FigureStudy {
  Sweep by_period;                      // L = 0.204 m: Figures 4 and 5
  Sweep by_length;                      // T = 0.75 s: Figures 6 and 7
  std::vector<SweepResult> infeasible;  // grid points without a periodic gait, with the reason
};

FigureStudy compute_figure_study(const Robot& robot, const FigureSettings& settings);

/// Figure 7's turnover in the paper: power falls past this step length, where the mean trunk
/// inclination is 45 degrees.
constexpr double kPaperTurnoverLength = 0.270;                     // m
constexpr double kPaperTurnoverInclination = 45.0 * M_PI / 180.0;  // rad

/// What one claim of section 4 comes to in BopBop.
enum class Verdict { holds, partly, not_reproduced };
const char* verdict_name(Verdict verdict);  // "holds", "partly", "not reproduced"

struct Claim {
  int figure = 0;      // the paper's figure number
  std::string paper;   // what the paper says
  std::string bopbop;  // what BopBop gives, with its numbers
  Verdict verdict = Verdict::holds;
};
/// One claim per sentence of section 4, in the paper's order.
std::vector<Claim> read_claims(const FigureStudy& study);

}  // namespace bopbop::study
