// The largest push each controller recovers from, at 16 phases of the step (docs/online.md,
// "Balance"): a force on the trunk's mass centre for 0.1 s, sideways (both ways) and fore-aft
// (both ways), during the third step of the paper's reference gait; recovered means four more
// steps walked without a fall. Bisection on the force to 1 N. Prints a Markdown table of the
// impulses (N s) and the smallest of each column.
//   build/release/bench/push_recovery [--quick]
#include "engine/director.hpp"
#include "reference_robot.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <vector>

namespace {

using namespace bopbop;

constexpr double kDuration = 0.1;                       // s, every push
constexpr double kMaxForce = 600.0;                     // N, the bisection's upper end
constexpr int kPushStep = 2;                            // the push comes during the third step
constexpr int kStepsAfter = 4;                          // and four more are walked
constexpr DirectorRates kRates{1000.0, 1000.0, 100.0};  // 1 ms ticks: the push starts to the millisecond

using test_support::reference_gait;

// Whether the walk survives `force` (N, world) for kDuration from `phase` of the push step.
bool recovers(Control control, const Vec3& force, double phase) {
  Director director(test_support::robot(), reference_gait(), kRates, control);
  const double period = reference_gait()->gait.step_period, push_at = (kPushStep + phase) * period;
  const Frame* f = &director.tick();
  while (f->time + 0.5 / kRates.display < push_at && !f->tipping) f = &director.tick();
  if (f->tipping) return false;  // it does not even walk to the push (open loop)
  Command push;
  push.kind = Command::push;
  push.force = {force.x(), force.y(), force.z()};
  push.duration = kDuration;
  director.post(push);
  while (f->step < kPushStep + 1 + kStepsAfter && !f->tipping) f = &director.tick();
  return !f->tipping;
}

// The largest force of `direction` (unit) recovered from, to 1 N (0 if none).
double largest_force(Control control, const Vec3& direction, double phase) {
  double low = 0.0, high = kMaxForce;
  if (!recovers(control, Vec3::Zero(), phase)) return 0.0;
  if (recovers(control, high * direction, phase)) return high;
  while (high - low > 1.0) {
    const double mid = 0.5 * (low + high);
    (recovers(control, mid * direction, phase) ? low : high) = mid;
  }
  return low;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const int phases = quick ? 4 : 16;
  const std::array<std::pair<const char*, Vec3>, 4> directions = {{{"left (+y)", Vec3::UnitY()},
                                                                   {"right (-y)", -Vec3::UnitY()},
                                                                   {"forward (+x)", Vec3::UnitX()},
                                                                   {"backward (-x)", -Vec3::UnitX()}}};
  const std::array<std::pair<const char*, Control>, 2> controls = {
      {{"balance", Control::balance}, {"tracking", Control::tracking}}};
  std::printf("| phase |");
  for (const auto& [cname, control] : controls)
    for (const auto& [dname, direction] : directions) std::printf(" %s %s |", cname, dname);
  std::printf("\n|---|");
  for (std::size_t i = 0; i < controls.size() * directions.size(); ++i) std::printf("---|");
  std::printf("\n");
  std::vector<double> smallest(controls.size() * directions.size(), kMaxForce * kDuration);
  for (int k = 0; k < phases; ++k) {
    const double phase = (k + 0.5) / phases;
    std::printf("| %.3f |", phase);
    std::size_t column = 0;
    for (const auto& [cname, control] : controls)
      for (const auto& [dname, direction] : directions) {
        const double impulse = largest_force(control, direction, phase) * kDuration;
        smallest[column] = std::min(smallest[column], impulse);
        ++column;
        std::printf(" %.1f |", impulse);
      }
    std::printf("\n");
    std::fflush(stdout);
  }
  std::printf("| smallest |");
  for (double s : smallest) std::printf(" **%.1f** |", s);
  std::printf("\n\nImpulses in N s (force x %.1f s); open loop walks no step at all (docs/online.md).\n", kDuration);
  return 0;
}
