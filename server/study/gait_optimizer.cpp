#include "gait_optimizer.hpp"

#include "sweep_runner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

namespace bopbop::study {

const std::vector<const char*> kCriterionNames = {"energy_per_metre", "mean_power", "peak_power",
                                                  "positive_work_per_metre"};

namespace {

constexpr double kInitialStep = 0.25;  // the first poll step: a quarter of each bound's width
// A move must lower the criterion by more than this fraction of it: the solver's own accuracy
// (Newton to 1e-9 on the periodicity residual) makes smaller differences noise.
constexpr double kNoise = 1e-9;
constexpr double kRefused = std::numeric_limits<double>::infinity();  // the extreme barrier

// A point of the box [0, 1]^n on the lattice of the poll steps: its key, so that no point is solved twice.
using LatticeKey = std::vector<long long>;
LatticeKey key_of(const std::vector<double>& x) {
  LatticeKey key;
  for (double v : x) key.push_back(std::llround(std::ldexp(v, 24)));  // 2^-24: far below the smallest step, 1e-5
  return key;
}

// The searched box, the speed and the criterion: from a point of [0, 1]^n to its gait and back.
struct SearchSpace {
  GaitParameters start;
  std::vector<SearchBound> bounds;
  std::optional<double> speed;

  GaitParameters gait_at(const std::vector<double>& x) const {
    GaitParameters g = start;
    for (std::size_t i = 0; i < bounds.size(); ++i)
      set_parameter(g, bounds[i].parameter, bounds[i].min + x[i] * (bounds[i].max - bounds[i].min));
    if (speed) g.step_length = *speed * g.step_period;  // L = v T
    return g;
  }
  std::vector<double> point_of(const GaitParameters& g) const {
    std::vector<double> x;
    for (const SearchBound& b : bounds)
      x.push_back(std::clamp((parameter_value(g, b.parameter) - b.min) / (b.max - b.min), 0.0, 1.0));
    return x;
  }
};

void check_bound(const SearchBound& b, const Sole& sole) {
  const Range range = parameter_range(b.parameter, sole);
  const char* unit = parameter_unit(b.parameter);
  check_range(b.parameter, b.min, range, unit);
  check_range(b.parameter, b.max, range, unit);
  if (!(b.min < b.max)) {
    std::ostringstream out;
    out << b.parameter << " needs bounds min < max, got " << b.min << " to " << b.max << " " << unit;
    throw ParameterError(b.parameter, out.str());
  }
}

// With a speed, step_period's bounds narrowed so that L = v T stays inside kLength.
void bound_period_by_speed(std::vector<SearchBound>& bounds, double v) {
  for (SearchBound& b : bounds) {
    if (b.parameter != "step_period") continue;
    b.min = std::max(b.min, GaitParameters::kLength.min / v);
    b.max = std::min(b.max, GaitParameters::kLength.max / v);
    if (!(b.min < b.max)) {
      std::ostringstream out;
      out << "speed " << v << " m/s leaves step_period no value within its bounds (L = speed T must stay between "
          << GaitParameters::kLength.min << " and " << GaitParameters::kLength.max << " m)";
      throw ParameterError("speed", out.str());
    }
  }
}

SearchSpace search_space(const GaitParameters& start, const OptimizeOptions& options, const Sole& sole) {
  if (options.vary.empty()) throw ParameterError("vary", "vary must name at least one parameter to search");
  check_range("max_evaluations", options.max_evaluations, OptimizeOptions::kMaxEvaluations, "");
  check_range("tolerance", options.tolerance, OptimizeOptions::kTolerance, "");
  SearchSpace space{start, options.vary, options.speed};
  std::set<std::string> seen;
  for (const SearchBound& b : space.bounds) {
    check_bound(b, sole);
    parameter_value(start, b.parameter);  // a segment the start's schedule has
    if (!seen.insert(b.parameter).second) throw ParameterError(b.parameter, b.parameter + " is in vary twice");
    if (options.speed && b.parameter == "step_length")
      throw ParameterError("step_length",
                           "step_length is speed x step_period when the speed is fixed: vary "
                           "step_period instead");
  }
  if (options.speed) {
    check_range("speed", *options.speed, kSpeed, "m/s");
    bound_period_by_speed(space.bounds, *options.speed);
  }
  space.start = space.gait_at(space.point_of(start));  // projected onto the box, L = v T
  validate(space.start, sole);
  return space;
}

// The 2n poll points x +- step e_i projected onto the box, less those already solved.
std::vector<std::vector<double>> poll_points(const std::vector<double>& x, double step,
                                             const std::set<LatticeKey>& solved) {
  std::vector<std::vector<double>> poll;
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (double sign : {1.0, -1.0}) {
      std::vector<double> p = x;
      p[i] = std::clamp(x[i] + sign * step, 0.0, 1.0);
      if (!solved.count(key_of(p))) poll.push_back(p);
    }
  }
  return poll;
}

// The incumbent: the best gait solved so far.
struct Incumbent {
  std::vector<double> x;
  Solution solution;
  double value = kRefused;
};

// Solves the poll on the options' threads, each from the incumbent; returns the best of it, if any
// lowers the criterion, and counts the refused ones.
std::optional<Incumbent> poll_best(const Robot& robot, const SearchSpace& space, const OptimizeOptions& options,
                                   const Incumbent& incumbent, const std::vector<std::vector<double>>& poll,
                                   int& infeasible) {
  std::vector<std::optional<Solution>> solved(poll.size());
  parallel_for(poll.size(), options.threads, [&](std::size_t i) {
    try {
      solved[i] = solve_near(robot, space.gait_at(poll[i]), options.rate, &incumbent.solution);
    } catch (const ParameterError&) {  // a step the legs cannot make: refused like an infeasible gait
    } catch (const InfeasibleGait&) {
    }
  });
  std::optional<Incumbent> best;
  const double threshold = incumbent.value - kNoise * std::abs(incumbent.value);
  for (std::size_t i = 0; i < poll.size(); ++i) {
    if (!solved[i]) {
      ++infeasible;
      continue;
    }
    const double value = criterion_value(options.criterion, *solved[i]);
    if (value < threshold && (!best || value < best->value)) best = Incumbent{poll[i], std::move(*solved[i]), value};
  }
  return best;
}

SearchStep step_of(const Incumbent& incumbent, int evaluations, double step) {
  return {evaluations, step, incumbent.value, incumbent.solution.gait};
}

}  // namespace

Criterion criterion_from_name(const std::string& name) {
  for (std::size_t i = 0; i < kCriterionNames.size(); ++i)
    if (name == kCriterionNames[i]) return static_cast<Criterion>(i);
  std::string accepted;
  for (const char* n : kCriterionNames) accepted += (accepted.empty() ? "" : ", ") + std::string(n);
  throw ParameterError("criterion", "criterion must be one of " + accepted + ", got '" + name + "'");
}

const char* criterion_name(Criterion criterion) { return kCriterionNames[static_cast<std::size_t>(criterion)]; }

const char* criterion_unit(Criterion criterion) {
  return criterion == Criterion::mean_power || criterion == Criterion::peak_power ? "W" : "J/m";
}

double criterion_value(Criterion criterion, const Solution& solution) {
  const Summary& s = solution.summary;
  switch (criterion) {
    case Criterion::energy_per_metre: return s.energy_per_metre;
    case Criterion::mean_power: return s.mean_power;
    case Criterion::peak_power: return s.peak_power;
    case Criterion::positive_work_per_metre:
      return s.mean_positive_power * solution.gait.step_period / solution.gait.step_length;  // W s / m = J/m
  }
  return kRefused;
}

void check_search(const GaitParameters& start, const OptimizeOptions& options, const Sole& sole) {
  search_space(start, options, sole);
}

SearchBound full_bound(const std::string& parameter, const Sole& sole) {
  const Range range = parameter_range(parameter, sole);
  return {parameter, range.min, range.max};
}

OptimizeResult optimize_gait(const Robot& robot, const GaitParameters& start, const OptimizeOptions& options) {
  const SearchSpace space = search_space(start, options, robot.model.sole);
  OptimizeResult result;
  result.criterion = options.criterion;
  result.speed = options.speed;
  result.bounds = space.bounds;
  Incumbent incumbent{space.point_of(space.start), {}, kRefused};
  try {
    incumbent.solution = solve_near(robot, space.start, options.rate, nullptr);
  } catch (const InfeasibleGait& e) {
    throw InfeasibleGait(std::string("the search's start gait has no periodic gait: ") + e.what());
  }
  incumbent.value = criterion_value(options.criterion, incumbent.solution);
  result.start = incumbent.solution;
  result.start_value = incumbent.value;
  result.evaluations = 1;
  double step = kInitialStep;
  result.step = step;
  std::set<LatticeKey> solved = {key_of(incumbent.x)};
  result.path.push_back(step_of(incumbent, result.evaluations, step));
  for (;;) {
    if (options.cancel && options.cancel->load()) {
      result.stop = "cancelled";
      break;
    }
    if (step < options.tolerance) {
      result.stop = "converged";
      break;
    }
    std::vector<std::vector<double>> poll = poll_points(incumbent.x, step, solved);
    const auto budget = static_cast<std::size_t>(options.max_evaluations - result.evaluations);
    if (poll.size() > budget) poll.resize(budget);
    if (poll.empty() && budget == 0) {
      result.stop = "max_evaluations";
      break;
    }
    for (const auto& p : poll) solved.insert(key_of(p));
    result.evaluations += static_cast<int>(poll.size());
    std::optional<Incumbent> best = poll_best(robot, space, options, incumbent, poll, result.infeasible);
    result.step = step;
    if (best) {
      incumbent = std::move(*best);
      result.path.push_back(step_of(incumbent, result.evaluations, step));
    } else {
      step *= 0.5;  // no poll point is better at this step: refine
    }
    if (options.progress) options.progress(result.evaluations, incumbent.value);
  }
  result.optimum = std::move(incumbent.solution);
  result.value = incumbent.value;
  try {
    result.reference = solve_near(robot, GaitParameters{}, options.rate, nullptr);
    result.reference_value = criterion_value(options.criterion, *result.reference);
  } catch (const ParameterError&) {  // a body on which the paper's gait cannot be walked: no reference
  } catch (const InfeasibleGait&) {
  }
  return result;
}

}  // namespace bopbop::study
