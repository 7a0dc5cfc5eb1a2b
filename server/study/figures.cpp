#include "figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace bopbop::study {

namespace {

// from, from + step, ..., to, rounded to the micro-unit so that the ends are exact: 0.5 + 28 *
// 0.025 must be 1.2, not 1.2000000000000002, which the range check would refuse.
std::vector<double> grid(double from, double to, double step) {
  const long n = std::lround((to - from) / step);
  std::vector<double> values;
  for (long i = 0; i <= n; ++i) values.push_back(std::round((from + static_cast<double>(i) * step) * 1e6) / 1e6);
  return values;
}

bool same_value(double a, double b) { return std::abs(a - b) < 1e-9; }

bool contains(const std::vector<double>& values, double v) {
  return std::any_of(values.begin(), values.end(), [v](double w) { return same_value(v, w); });
}

// `values` and `extra` together, sorted, each value once.
std::vector<double> merged(std::vector<double> values, const std::vector<double>& extra) {
  for (double v : extra)
    if (!contains(values, v)) values.push_back(v);
  std::sort(values.begin(), values.end());
  return values;
}

// The paper's pen (section 4) over two steps. The samples are of the step on the right foot, in
// its support-foot frame, whose origin is half the foot spacing (the hip width) to the right of
// the walking line. The next step is the mirror image on the left foot, which landed at x = L.
PenPath pen_path(const Solution& solution, double hip_width) {
  const Samples& s = solution.samples;
  const double L = solution.gait.step_length, T = solution.gait.step_period, half = 0.5 * hip_width;
  PenPath path{solution.gait, {}};
  path.points.reserve(2 * s.size());
  for (int step = 0; step < 2; ++step) {
    for (std::size_t k = step == 0 ? 0 : 1; k < s.size(); ++k) {  // the second step's first sample is the first's last
      PenPoint p;
      p.phase = step + s.t[k] / T;
      p.x = s.pen[k][0] + step * L;
      p.y = step == 0 ? s.pen[k][1] - half : half - s.pen[k][1];
      p.x_from_advance = p.x - L * p.phase;
      path.points.push_back(p);
    }
  }
  // About its mean, so that paths of different L share one axis and their ranges compare at a glance.
  double mean = 0;
  for (const PenPoint& p : path.points) mean += p.x_from_advance / static_cast<double>(path.points.size());
  for (PenPoint& p : path.points) p.x_from_advance -= mean;
  return path;
}

// The trunk's balance costs what the two waist joints spend: trapezoidal integral of their
// |P_i q̇_i| over the step, per metre walked.
double waist_energy_per_metre(const Samples& s, double step_length) {
  const auto waist_power = [&s](std::size_t k) {
    return std::abs(s.power[k][waist_pitch]) + std::abs(s.power[k][waist_roll]);
  };
  double energy = 0;
  for (std::size_t k = 1; k < s.size(); ++k)
    energy += 0.5 * (s.t[k] - s.t[k - 1]) * (waist_power(k) + waist_power(k - 1));
  return energy / step_length;
}

// One sweep's solved gaits, and the pen paths at `pen_values` of the swept parameter.
void collect(const SweepResult& result, double swept, const std::vector<double>& pen_values, const Model& model,
             Sweep& sweep, std::vector<SweepResult>& infeasible) {
  if (!result.solution) {
    infeasible.push_back(result);
    return;
  }
  const Solution& sol = *result.solution;
  sweep.points.push_back({sol.gait, sol.summary, waist_energy_per_metre(sol.samples, sol.gait.step_length)});
  if (contains(pen_values, swept)) sweep.paths.push_back(pen_path(sol, model.leg.hip_width));
}

}  // namespace

FigureSettings paper_figure_settings() {
  FigureSettings s;
  s.periods = grid(GaitParameters::kPeriod.min, GaitParameters::kPeriod.max, 0.025);
  s.lengths = merged(grid(0.05, 0.34, 0.01), {GaitParameters{}.step_length});
  s.pen_periods = {0.5, 0.6, 0.75, 0.9, 1.05, 1.2};
  s.pen_lengths = {0.06, 0.13, 0.204, 0.27, 0.34};
  return s;
}

FigureStudy compute_figure_study(const Robot& robot, const FigureSettings& settings) {
  const GaitParameters reference;  // the paper's gait and ZMP table
  const std::vector<double> periods = merged(settings.periods, settings.pen_periods);
  const std::vector<double> lengths = merged(settings.lengths, settings.pen_lengths);
  // One grid for both sweeps, so that all cores share the whole work and one progress count.
  std::vector<GaitParameters> gaits = sweep_grid(reference, "step_period", periods);
  const std::vector<GaitParameters> by_length = sweep_grid(reference, "step_length", lengths);
  gaits.insert(gaits.end(), by_length.begin(), by_length.end());

  SweepOptions options;
  options.threads = settings.threads;
  options.keep_samples = true;  // the pen paths and the waist's energy need them
  options.progress = settings.progress;
  const std::vector<SweepResult> results = run_sweep(robot, gaits, options);

  FigureStudy study;
  for (std::size_t i = 0; i < periods.size(); ++i)
    collect(results[i], periods[i], settings.pen_periods, robot.model, study.by_period, study.infeasible);
  for (std::size_t i = 0; i < lengths.size(); ++i)
    collect(results[periods.size() + i], lengths[i], settings.pen_lengths, robot.model, study.by_length,
            study.infeasible);
  return study;
}

const char* verdict_name(Verdict verdict) {
  switch (verdict) {
    case Verdict::holds: return "holds";
    case Verdict::partly: return "partly";
    case Verdict::not_reproduced: return "not reproduced";
  }
  return "";
}

namespace {

// A quantity of a sweep against the swept parameter.
struct Curve {
  std::vector<double> x, y;
};

// How a swept parameter is named in a claim: "T = 0.75 s".
struct Swept {
  double GaitParameters::*member;
  const char* symbol;
  const char* unit;
  int decimals;
};
const Swept kByPeriod{&GaitParameters::step_period, "T", "s", 3};
const Swept kByLength{&GaitParameters::step_length, "L", "m", 3};

// How a quantity is shown: SI value times `scale`, in `unit`.
struct Quantity {
  const char* name;
  double scale;
  const char* unit;
  int decimals;
};

Curve curve(const Sweep& sweep, const Swept& swept, double (*quantity)(const StudyPoint&)) {
  Curve c;
  for (const StudyPoint& p : sweep.points) {
    c.x.push_back(p.gait.*swept.member);
    c.y.push_back(quantity(p));
  }
  return c;
}

std::string number(double v, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}
std::string signed_number(double v, int decimals) { return (v >= 0 ? "+" : "") + number(v, decimals); }

std::size_t nearest(const Curve& c, double x) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < c.x.size(); ++i)
    if (std::abs(c.x[i] - x) < std::abs(c.x[best] - x)) best = i;
  return best;
}

// dy/dx at point i: central difference, one-sided at the ends of the grid.
double slope_at(const Curve& c, std::size_t i) {
  const std::size_t a = i > 0 ? i - 1 : i, b = i + 1 < c.x.size() ? i + 1 : i;
  return b > a ? (c.y[b] - c.y[a]) / (c.x[b] - c.x[a]) : 0.0;
}

// The longest stretch of the grid through point i over which y moves in `direction` (+1 rises,
// -1 falls) at every step.
struct Run {
  std::size_t first, last;
};
Run monotone_run(const Curve& c, std::size_t i, int direction) {
  const auto moves = [&](std::size_t k) { return direction * (c.y[k + 1] - c.y[k]) > 0; };
  Run r{i, i};
  while (r.first > 0 && moves(r.first - 1)) --r.first;
  while (r.last + 1 < c.y.size() && moves(r.last)) ++r.last;
  return r;
}

// holds: the claimed direction over the whole grid; partly: over a part of it that contains the
// reference gait; not reproduced otherwise.
Verdict monotone_verdict(const Curve& c, const Run& run) {
  if (run.first == 0 && run.last + 1 == c.y.size()) return Verdict::holds;
  return run.last > run.first ? Verdict::partly : Verdict::not_reproduced;
}

std::string at(const Curve& c, std::size_t i, const Quantity& q, const Swept& s, bool named) {
  return number(c.y[i] * q.scale, q.decimals) + " " + q.unit + " at " + (named ? std::string(s.symbol) + " = " : "") +
         number(c.x[i], s.decimals) + " " + s.unit;
}

// "lateral excursion 36.5 mm at T = 0.500 s, 64.2 mm at 0.750 s, 97.6 mm at 1.200 s; slope +105.2
// mm/s at the reference gait; rises at every step of the grid."
std::string describe_trend(const Curve& c, std::size_t reference, const Quantity& q, const Swept& s, int direction,
                           const Run& run) {
  std::string text = std::string(q.name) + " " + at(c, 0, q, s, true) + ", " + at(c, reference, q, s, false) + ", " +
                     at(c, c.y.size() - 1, q, s, false) + "; slope " +
                     signed_number(slope_at(c, reference) * q.scale, q.decimals) + " " + q.unit + "/" + s.unit +
                     " at the reference gait; ";
  const char* moves = direction > 0 ? "rises" : "falls";
  if (monotone_verdict(c, run) == Verdict::holds) return text + moves + " at every step of the grid";
  text += std::string(moves) + " only from " + s.symbol + " = " + number(c.x[run.first], s.decimals) + " to " +
          number(c.x[run.last], s.decimals) + " " + s.unit;
  const auto extreme =
      direction > 0 ? std::min_element(c.y.begin(), c.y.end()) : std::max_element(c.y.begin(), c.y.end());
  const std::size_t e = static_cast<std::size_t>(extreme - c.y.begin());
  return text + " (" + (direction > 0 ? "lowest, " : "highest, ") + at(c, e, q, s, true) + ")";
}

Claim trend_claim(int figure, const char* paper, const Sweep& sweep, const Swept& s,
                  double (*quantity)(const StudyPoint&), const Quantity& q, int direction) {
  const Curve c = curve(sweep, s, quantity);
  const std::size_t reference = nearest(c, GaitParameters{}.*s.member);
  const Run run = monotone_run(c, reference, direction);
  return {figure, paper, describe_trend(c, reference, q, s, direction, run), monotone_verdict(c, run)};
}

// Figure 7's turnover: where power against step length peaks, and the mean trunk inclination
// there. It holds when the peak is inside the grid and the trunk leans near the paper's 45 degrees.
Claim turnover_claim(const Sweep& sweep) {
  const double deg = 180.0 / M_PI;
  const Curve power = curve(sweep, kByLength, [](const StudyPoint& p) { return p.summary.mean_power; });
  const Curve lean = curve(sweep, kByLength, [](const StudyPoint& p) { return p.summary.trunk_inclination_mean; });
  const Curve pitch = curve(sweep, kByLength, [](const StudyPoint& p) { return p.summary.trunk_pitch_mean; });
  const std::size_t peak = static_cast<std::size_t>(std::max_element(power.y.begin(), power.y.end()) - power.y.begin());
  const std::size_t paper = nearest(lean, kPaperTurnoverLength), last = power.y.size() - 1;
  const auto [lean_min, lean_max] = std::minmax_element(lean.y.begin(), lean.y.end());
  const std::string trunk = "mean trunk inclination " + number(lean.y[paper] * deg, 1) +
                            " deg at L = " + number(lean.x[paper], 3) + " m (" + number(*lean_min * deg, 1) + " to " +
                            number(*lean_max * deg, 1) + " deg over the sweep; mean sagittal pitch " +
                            number(pitch.y[paper] * deg, 1) + " deg)";
  Claim claim{7,
              "Past L = 0.270 m the trend reverses and power falls; there the mean trunk inclination is 45 deg "
              "(centripetal forces of the quasi-elliptic trunk motion help)",
              "", Verdict::not_reproduced};
  if (peak == last) {
    claim.bopbop = "no turnover: power still rises at L = " + number(power.x[last], 3) + " m (slope " +
                   signed_number(slope_at(power, last), 1) + " W/m there); " + trunk;
    return claim;
  }
  claim.bopbop = "power peaks at L = " + number(power.x[peak], 3) + " m (" + number(power.y[peak], 2) +
                 " W) and falls past it; mean trunk inclination there " + number(lean.y[peak] * deg, 1) + " deg; " +
                 trunk;
  const bool leans_like_paper = std::abs(lean.y[peak] - kPaperTurnoverInclination) < 10.0 / deg;
  if (peak > 0) claim.verdict = leans_like_paper ? Verdict::holds : Verdict::partly;  // at 0 it only falls
  return claim;
}

}  // namespace

std::vector<Claim> read_claims(const FigureStudy& study) {
  const Quantity lateral{"pen lateral excursion", 1000.0, "mm", 1};
  const Quantity fore_aft{"pen fore-aft excursion", 1000.0, "mm", 1};
  const Quantity power{"mean required power", 1.0, "W", 2};
  const Quantity energy{"energy per metre", 1.0, "J/m", 2};
  return {
      trend_claim(
          4, "The longer the step period, the further the trunk moves sideways (lateral balance)", study.by_period,
          kByPeriod, [](const StudyPoint& p) { return p.summary.pen_lateral_excursion; }, lateral, +1),
      trend_claim(
          5, "The slower the step, the less power it takes", study.by_period, kByPeriod,
          [](const StudyPoint& p) { return p.summary.mean_power; }, power, -1),
      trend_claim(
          5, "... but the energy spent per metre increases: more energy goes to keeping balance", study.by_period,
          kByPeriod, [](const StudyPoint& p) { return p.summary.energy_per_metre; }, energy, +1),
      trend_claim(
          6, "The longer the step, the more the trunk moves back and forth (sagittal balance)", study.by_length,
          kByLength, [](const StudyPoint& p) { return p.summary.pen_forward_excursion; }, fore_aft, +1),
      trend_claim(
          7, "The larger the step, the greater the required power", study.by_length, kByLength,
          [](const StudyPoint& p) { return p.summary.mean_power; }, power, +1),
      turnover_claim(study.by_length),
  };
}

}  // namespace bopbop::study
