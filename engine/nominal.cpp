#include "nominal.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace bopbop {

VecA mirrored(const VecA& v) {
  VecA m = v;
  for (Side s : {Side::right, Side::left}) {
    const Side o = other(s);
    m[ankle_of(s)] = v[ankle_of(o)];
    m[knee_of(s)] = v[knee_of(o)];
    m[hip_of(s)] = v[hip_of(o)];
  }
  m[waist_roll] = -v[waist_roll];  // W = diag(+1, -1) on (pitch, roll)
  return m;
}

VecA to_vec(const JointValues& v) { return Eigen::Map<const VecA>(v.data()); }

Nominal::Nominal(std::shared_ptr<const Solution> solution) : solution_(std::move(solution)) {
  if (!solution_) throw ParameterError("gait", "no gait given");
  const Solution& sol = *solution_;
  const Samples& x = sol.samples;
  const std::size_t n = x.size();
  if (sol.support != Side::right)
    throw ParameterError("gait", "the solved step must have the right foot as support (the left one is its mirror)");
  if (n < 2 || x.q.size() != n || x.qd.size() != n || x.qdd.size() != n || x.torque.size() != n)
    throw ParameterError("gait", "the gait has no samples of q, q̇, q̈ and torque");
  period_ = sol.gait.step_period;
  if (x.t.front() != 0.0 || std::abs(x.t.back() - period_) > 1e-9 * period_)
    throw ParameterError("gait", "the gait's samples must span its step, 0 to T");
  const ZmpSchedule& schedule = sol.gait.zmp_schedule;
  if (schedule.empty() || schedule.size() > GaitParameters::kMaxSegments)
    throw ParameterError("gait", "the gait has no usable ZMP schedule");
  segments_ = static_cast<int>(schedule.size());
  // Segment i holds the samples with b_{i-1} <= t < b_i, b_i = until_i T as TrunkSystem computes it
  // (a sample on a breakpoint carries the new piece's torque); the last also holds t = T.
  int k = 0;
  for (int i = 0; i < segments_; ++i) {
    const bool last = i == segments_ - 1;
    end_[i] = last ? period_ : schedule[i].until * period_;
    first_[i] = k;
    while (k < static_cast<int>(n) && (last || x.t[k] < end_[i])) ++k;
    last_[i] = k - 1;
    if (last_[i] < first_[i]) {
      std::ostringstream out;
      out << "ZMP segment " << i << " of the gait has no sample: solve it at a higher rate";
      throw ParameterError("gait", out.str());
    }
  }
}

void Nominal::at(double t, int segment, Side support, NominalPoint& out) const {
  const Samples& x = solution_->samples;
  const int first = first_[segment], last = last_[segment];
  const int m = std::min(4, last - first + 1);
  // The sample at or before t within the segment (the grid is uniform but for the last interval).
  const double interval = x.t[1] - x.t[0];
  int k = std::clamp(static_cast<int>(std::floor(t / interval)), first, last);
  while (k > first && x.t[k] > t) --k;
  while (k < last && x.t[k + 1] <= t) ++k;
  const int s0 = std::clamp(k - 1, first, last - m + 1);
  // Lagrange weights w_j = prod_{i != j} (t - t_i) / (t_j - t_i) over the stencil s0 .. s0 + m - 1.
  std::array<double, 4> w{};
  for (int j = 0; j < m; ++j) {
    w[j] = 1.0;
    for (int i = 0; i < m; ++i)
      if (i != j) w[j] *= (t - x.t[s0 + i]) / (x.t[s0 + j] - x.t[s0 + i]);
  }
  out.q.setZero();
  out.qd.setZero();
  out.qdd.setZero();
  out.torque.setZero();
  for (int j = 0; j < m; ++j) {
    out.q += w[j] * to_vec(x.q[s0 + j]);
    out.qd += w[j] * to_vec(x.qd[s0 + j]);
    out.qdd += w[j] * to_vec(x.qdd[s0 + j]);
    out.torque += w[j] * to_vec(x.torque[s0 + j]);
  }
  out.zmp = zmp_point(solution_->gait.zmp_schedule[static_cast<std::size_t>(segment)], support).head<2>();
  if (support == Side::left) {
    out.q = mirrored(out.q);
    out.qd = mirrored(out.qd);
    out.qdd = mirrored(out.qdd);
    out.torque = mirrored(out.torque);
  }
}

}  // namespace bopbop
