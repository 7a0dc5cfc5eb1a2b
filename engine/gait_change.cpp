#include "gait_change.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace bopbop {

namespace {

constexpr double kPhaseStep = 0.1;  // the most a ZMP segment's end moves in one step (phase)

// Equal parts that keep |to - from| / parts within `step`.
int parts_for(double from, double to, double step) {
  return static_cast<int>(std::ceil(std::abs(to - from) / step - 1e-9));
}

int parts_of(const GaitParameters& from, const GaitParameters& to, const GaitChangeSettings& s) {
  int parts = std::max({1, parts_for(from.step_period, to.step_period, s.period_step),
                        parts_for(from.step_length, to.step_length, s.length_step)});
  if (from.zmp_schedule.size() != to.zmp_schedule.size()) return std::max(parts, 2);
  for (std::size_t i = 0; i < from.zmp_schedule.size(); ++i) {
    const ZmpSegment &a = from.zmp_schedule[i], &b = to.zmp_schedule[i];
    parts = std::max({parts, parts_for(a.x, b.x, s.zmp_step), parts_for(a.y, b.y, s.zmp_step),
                      parts_for(a.until, b.until, kPhaseStep)});
  }
  return parts;
}

double lerp(double a, double b, double alpha) { return a + alpha * (b - a); }

GaitParameters between(const GaitParameters& from, const GaitParameters& to, double alpha) {
  GaitParameters g;
  g.step_period = lerp(from.step_period, to.step_period, alpha);
  g.step_length = lerp(from.step_length, to.step_length, alpha);
  if (from.zmp_schedule.size() != to.zmp_schedule.size()) {
    g.zmp_schedule = alpha <= 0.5 ? from.zmp_schedule : to.zmp_schedule;
    return g;
  }
  g.zmp_schedule = from.zmp_schedule;
  for (std::size_t i = 0; i < g.zmp_schedule.size(); ++i) {
    const ZmpSegment &a = from.zmp_schedule[i], &b = to.zmp_schedule[i];
    g.zmp_schedule[i] = {i + 1 == g.zmp_schedule.size() ? 1.0 : lerp(a.until, b.until, alpha), lerp(a.x, b.x, alpha),
                         lerp(a.y, b.y, alpha)};
  }
  return g;
}

std::string gait_text(const GaitParameters& g) {
  std::ostringstream out;
  out << std::setprecision(3) << "T = " << g.step_period << " s, L = " << g.step_length << " m";
  return out.str();
}

// Solves the intermediates along `path` (all but its last, the target), each warm from the one
// before, cold again if that fails. The reason when one has no periodic gait.
std::string solve_path(const Robot& robot, const Solution& walked, const std::vector<GaitParameters>& path, double rate,
                       std::vector<std::shared_ptr<const Solution>>& plan) {
  const Solution* neighbour = &walked;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    SolveOptions options;
    options.rate = rate;
    options.warm_start = neighbour;
    try {
      try {
        plan.push_back(std::make_shared<const Solution>(solve_gait(robot.model, robot.human, path[k], options)));
      } catch (const InfeasibleGait&) {
        options.warm_start = nullptr;
        plan.push_back(std::make_shared<const Solution>(solve_gait(robot.model, robot.human, path[k], options)));
      }
    } catch (const std::exception& e) {  // InfeasibleGait, or a ParameterError of a path off the ranges
      return "the gait on the way at " + gait_text(path[k]) + " has no periodic solution (" + e.what() + ")";
    }
    neighbour = plan.back().get();
  }
  return "";
}

}  // namespace

std::vector<GaitParameters> continuation(const GaitParameters& from, const GaitParameters& to,
                                         const GaitChangeSettings& settings) {
  const int parts = parts_of(from, to, settings);
  std::vector<GaitParameters> path;
  path.reserve(static_cast<std::size_t>(parts));
  for (int k = 1; k < parts; ++k) path.push_back(between(from, to, static_cast<double>(k) / parts));
  path.push_back(to);
  return path;
}

GaitChange plan_gait_change(const Robot& robot, const Snapshot& now, std::shared_ptr<const Solution> target,
                            const GaitChangeSettings& settings) {
  GaitChange change;
  const Solution& walked = *now.modules.motion().gait();
  const std::vector<GaitParameters> path = continuation(walked.gait, target->gait, settings);
  const Samples& samples = target->samples;
  const double rate = 1.0 / (samples.t[1] - samples.t[0]);  // the target's: the walk's gaits sampled alike
  change.reason = solve_path(robot, walked, path, rate, change.plan);
  if (!change.reason.empty()) return change;
  change.plan.push_back(std::move(target));

  // Walked ahead on a copy, tick by tick as the Director would: to the new gait, then steps_after steps of it.
  Snapshot ahead = now;
  MotionCoordinator& motion = ahead.modules.motion();
  motion.set_gait(change.plan);
  const long last_step = motion.step() + static_cast<long>(change.plan.size()) + settings.steps_after;
  const double start = motion.time();
  for (long drawer = ahead.drawer_watch + 1; motion.step() < last_step && !motion.fallen(); ++drawer) {
    ahead.modules.run_motion(drawer);
    ahead.modules.run_world(drawer);
  }
  change.ahead = motion.time() - start;
  change.walkable = !motion.fallen();
  if (!change.walkable) {
    std::ostringstream out;
    out << std::setprecision(3) << "walked ahead through " << change.plan.size() << " steps to "
        << gait_text(path.back()) << ", " << motion.reason();
    change.reason = out.str();
  }
  return change;
}

}  // namespace bopbop
