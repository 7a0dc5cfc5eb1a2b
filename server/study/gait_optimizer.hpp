#pragma once
// The cheapest gait: a search over gait parameters (the names of gait_grid.hpp) within bounds, for
// the gait that minimises a criterion of its power (physics.md, "Outputs of a solved gait"). The
// paper's future work (section 5) asks for trajectories "as a result of the minimisation of some
// performance criterion, such as the power required".
//
// The method is compass search, a generalised pattern search (Kolda, Lewis and Torczon,
// "Optimization by direct search", SIAM Review 45(3), 2003), on the box of the bounds scaled to
// [0, 1]^n. Each iteration polls the 2n points x +- D e_i (projected onto the box) and moves to the
// best that lowers the criterion; when none does, the step D is halved; the search ends when D falls
// below the tolerance. Why this method: it needs no derivatives (the criterion is the solver's
// output); bounds are a projection; and a gait the solver refuses (no periodic gait, the trunk out
// of its joint limits, a step the legs cannot make) is simply never taken: the extreme barrier
// f = +inf, under which pattern search keeps its convergence to a point no poll direction improves
// (Audet and Dennis, SIAM J. Optim. 17(1), 2006), where a penalty would invent a value for a gait that
// does not exist. The poll points are solved in parallel, each warm-started from the incumbent,
// so the search takes the same path on any number of threads.
#include "gait_grid.hpp"

#include "engine/offline_stage.hpp"

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace bopbop::study {

/// What the search minimises, from a solved gait's summary.
enum class Criterion {
  energy_per_metre,         // J/m: the required power's energy per step over L
  mean_power,               // W: the required power sum_i |P_i q̇_i|, mean over the step
  peak_power,               // W: its largest value
  positive_work_per_metre,  // J/m: sum_i max(P_i q̇_i, 0) over the step, per metre: mean_positive_power T / L
};
/// The criteria's names, in the order of Criterion.
extern const std::vector<const char*> kCriterionNames;
/// The criterion named `name`.
/// @throws ParameterError naming "criterion" for any other name, listing the accepted ones.
Criterion criterion_from_name(const std::string& name);
/// "energy_per_metre", ...
const char* criterion_name(Criterion criterion);
/// "J/m" or "W".
const char* criterion_unit(Criterion criterion);
/// The criterion of a solved gait, in criterion_unit(). Throws nothing.
double criterion_value(Criterion criterion, const Solution& solution);

/// A searched parameter and its bounds, in its unit (s or m), min < max.
struct SearchBound {
  std::string parameter;
  double min = 0.0, max = 0.0;
};
/// The whole accepted range of `parameter` on a body with `sole` (parameter_range()).
/// @throws ParameterError as parameter_range().
SearchBound full_bound(const std::string& parameter, const Sole& sole);

/// The walking speeds a gait can have, L / T (m/s): the shortest step at the longest period to the
/// longest at the shortest.
constexpr Range kSpeed{GaitParameters::kLength.min / GaitParameters::kPeriod.max,
                       GaitParameters::kLength.max / GaitParameters::kPeriod.min};

struct OptimizeOptions {
  Criterion criterion = Criterion::energy_per_metre;
  std::vector<SearchBound> vary;  // the searched parameters; the others keep the start's values
  std::optional<double> speed;    // m/s: when set, every gait has L = speed T (step_length is not searched)
  int max_evaluations = 1000;     // solves of the search (the start's included), at most
  double tolerance = 1e-3;        // the final step, as a fraction of each bound's width
  double rate = 250.0;            // Hz, samples of each solution (the summary is computed from them)
  int threads = 0;                // 0: every core
  std::function<void(int evaluations, double best)> progress;  // after each poll, from the calling thread
  const std::atomic<bool>* cancel = nullptr;                   // stops between polls when set
  static constexpr Range kMaxEvaluations{1.0, 100000.0};
  static constexpr Range kTolerance{1e-5, 0.1};
};

/// A point of the search's path: the incumbent after `evaluations` solves.
struct SearchStep {
  int evaluations = 0;
  double step = 0.0;   // the poll step D then, a fraction of each bound's width
  double value = 0.0;  // the criterion, criterion_unit()
  GaitParameters gait;
};

struct OptimizeResult {
  Criterion criterion = Criterion::energy_per_metre;
  std::optional<double> speed;      // m/s, as asked
  std::vector<SearchBound> bounds;  // as searched: with a speed, step_period's within L = speed T's range
  Solution optimum;                 // samples at the options' rate
  double value = 0.0;
  Solution start;  // the start gait, projected onto the bounds (and the speed)
  double start_value = 0.0;
  std::optional<Solution> reference;  // the paper's reference gait (GaitParameters{}), unless infeasible on this body
  double reference_value = 0.0;
  std::vector<SearchStep> path;  // the start, then every move
  int evaluations = 0;           // solves, the start's included
  int infeasible = 0;            // of them, gaits the solver refused
  double step = 0.0;             // the last poll step: no point that far along an axis is better
  std::string stop;              // "converged" (step below the tolerance), "max_evaluations" or "cancelled"
};

/// Checks what optimize_gait() checks before it solves anything.
/// @throws ParameterError as optimize_gait().
void check_search(const GaitParameters& start, const OptimizeOptions& options, const Sole& sole);

/// Searches the gait that minimises options.criterion from `start` within options.vary.
/// @throws ParameterError naming the field: "vary" when it is empty; a parameter that is unknown,
///   twice in vary, bounded outside parameter_range() or with min >= max, or "step_length" with a
///   speed; "speed" outside kSpeed (m/s) or leaving step_period no value within its bounds;
///   "max_evaluations" or "tolerance" outside their ranges; or a field of the start (validate()).
/// @throws InfeasibleGait when the start (projected onto the bounds) has no periodic gait.
OptimizeResult optimize_gait(const Robot& robot, const GaitParameters& start, const OptimizeOptions& options);

}  // namespace bopbop::study
