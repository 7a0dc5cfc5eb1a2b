#include "leg_motion.hpp"

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

// The method (docs/physics.md, "Prescribed leg kinematics q0"): the human thigh and shank pitches
// give the shapes of the hip and swing-ankle paths (step 1), fitted by constrained degree-8
// polynomials (step 2), scaled to BopBop's step (step 3) and hip height (step 4), then turned into
// joint angles by each leg's inverse kinematics (step 5).
namespace bopbop {
namespace {

constexpr int kDegree = PhasePolynomial::kDegree;
constexpr int kCoefficients = kDegree + 1;
constexpr int kHumanSamples = 41;          // uniform phases per human window (the data are 1 % apart)
constexpr int kCheckSamples = 2001;        // phases at which the knee rule and the joint limits are applied
constexpr double kStraightestKnee = 0.15;  // rad, knee flexion of the more extended leg at its straightest
constexpr double kPeakClearance = 0.05;    // swing sole peak height / (thigh + shank)
constexpr double kMinLengthPerLeg = 0.04, kMaxLengthPerLeg = 0.815;  // step length / (thigh + shank)

using Coefficients = Eigen::Matrix<double, kCoefficients, 1>;
using Row = Eigen::Matrix<double, 1, kCoefficients>;
using HumanCurve = std::array<double, kHumanSamples>;

std::string number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// ---- Reading the human gait file ----------------------------------------------------------------

[[noreturn]] void fail_at(const std::string& path, int line, const std::string& what) {
  throw ModelError(path + ":" + std::to_string(line) + ": " + what);
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

// A whole field as a finite number (surrounding blanks allowed).
bool parse_number(const std::string& text, double& value) {
  const char* begin = text.c_str();
  char* end = nullptr;
  value = std::strtod(begin, &end);
  if (end == begin) return false;
  while (*end == ' ' || *end == '\t') ++end;
  return *end == '\0' && std::isfinite(value);
}

// The percentage after "<event> at " in a comment line, e.g. "ipsilateral toe-off at 64.1 %".
bool parse_event(const std::string& comment, const std::string& event, double& percent) {
  const std::string key = event + " at ";
  const std::size_t at = comment.find(key);
  if (at == std::string::npos) return false;
  const char* begin = comment.c_str() + at + key.size();
  char* end = nullptr;
  percent = std::strtod(begin, &end);
  return end != begin;
}

int column(const std::vector<std::string>& header, const std::string& name, const std::string& path, int line) {
  const auto it = std::find(header.begin(), header.end(), name);
  if (it == header.end()) fail_at(path, line, "the header row has no column '" + name + "'");
  return static_cast<int>(it - header.begin());
}

double field_number(const std::vector<std::string>& fields, int col, const std::vector<std::string>& header,
                    const std::string& path, int line) {
  double value = 0.0;
  if (!parse_number(fields[col], value))
    fail_at(path, line, "field '" + header[col] + "' is not a number: '" + fields[col] + "'");
  return value;
}

constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;

}  // namespace

HumanGait load_human_gait(const std::string& csv_path) {
  std::ifstream in(csv_path);
  if (!in) throw ModelError(csv_path + ": cannot open the human gait file");
  HumanGait gait;
  gait.source = csv_path;
  double ipsilateral = -1.0, contralateral = -1.0;
  int events_line = 0, last_line = 0;
  std::vector<std::string> header;
  int pct = -1, thigh = -1, shank = -1;
  std::string line;
  for (int line_number = 1; std::getline(in, line); ++line_number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    if (line[0] == '#') {
      if (parse_event(line, "ipsilateral toe-off", ipsilateral) &&
          parse_event(line, "contralateral toe-off", contralateral))
        events_line = line_number;
      continue;
    }
    const std::vector<std::string> fields = split_fields(line);
    if (header.empty()) {
      header = fields;
      pct = column(header, "pct_gait_cycle", csv_path, line_number);
      thigh = column(header, "thigh_angle_from_vertical_deg", csv_path, line_number);
      shank = column(header, "shank_angle_from_vertical_deg", csv_path, line_number);
      continue;
    }
    if (fields.size() != header.size())
      fail_at(csv_path, line_number,
              "expected " + std::to_string(header.size()) + " comma-separated fields, found " +
                  std::to_string(fields.size()));
    const double phase = field_number(fields, pct, header, csv_path, line_number) / 100.0;
    if (!gait.phase.empty() && !(phase > gait.phase.back()))
      fail_at(csv_path, line_number, "pct_gait_cycle must increase from row to row");
    gait.phase.push_back(phase);
    // The file's angles are + with the distal end forward; BopBop's pitch is + with it behind.
    gait.thigh_pitch.push_back(-kRadPerDeg * field_number(fields, thigh, header, csv_path, line_number));
    gait.shank_pitch.push_back(-kRadPerDeg * field_number(fields, shank, header, csv_path, line_number));
    last_line = line_number;
  }
  if (header.empty()) throw ModelError(csv_path + ": no header row");
  if (gait.phase.size() < 2 || gait.phase.front() != 0.0 || gait.phase.back() != 1.0)
    fail_at(csv_path, last_line, "the rows must run from pct_gait_cycle 0 to 100");
  if (events_line == 0)
    throw ModelError(csv_path +
                     ": no comment line stating the gait events "
                     "('# ipsilateral toe-off at X %; contralateral toe-off at Y %')");
  gait.ipsilateral_toe_off = ipsilateral / 100.0;
  gait.contralateral_toe_off = contralateral / 100.0;
  const double single_support_end = gait.contralateral_toe_off + 1.0 - gait.ipsilateral_toe_off;
  if (!(gait.contralateral_toe_off > 0.0 && single_support_end < gait.ipsilateral_toe_off &&
        gait.ipsilateral_toe_off < 1.0))
    fail_at(csv_path, events_line,
            "the toe-offs must leave single support (contralateral toe-off plus the swing's length) ending "
            "before the ipsilateral toe-off");
  return gait;
}

namespace {

// ---- Human paths on BopBop's legs (method step 1) -----------------------------------------------

// y(p) on the polyline (x, y); x strictly increasing and x.front() <= p <= x.back().
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double p) {
  const auto upper = std::upper_bound(x.begin() + 1, x.end() - 1, p);
  const std::size_t k = static_cast<std::size_t>(upper - x.begin());
  const double w = (p - x[k - 1]) / (x[k] - x[k - 1]);
  return (1.0 - w) * y[k - 1] + w * y[k];
}

struct Sagittal {
  double x, z;
};

// The hip seen from the ankle, (x, z) = l_s (sin phi_s, cos phi_s) + l_t (sin phi_t, cos phi_t).
Sagittal ankle_to_hip(double thigh, double shank, double thigh_pitch, double shank_pitch) {
  return {shank * std::sin(shank_pitch) + thigh * std::sin(thigh_pitch),
          shank * std::cos(shank_pitch) + thigh * std::cos(thigh_pitch)};
}

// At kHumanSamples uniform fractions u of each window, in the stance-ankle frame.
struct HumanPaths {
  HumanCurve u, hip_x, hip_z, ankle_x, ankle_z;
};

HumanPaths human_paths(const HumanGait& gait, double thigh, double shank) {
  const double stance_begin = gait.contralateral_toe_off;
  const double swing_begin = gait.ipsilateral_toe_off;
  const double window = 1.0 - swing_begin;
  HumanPaths human;
  for (int k = 0; k < kHumanSamples; ++k) {
    const double u = k / double(kHumanSamples - 1);
    const double ps = stance_begin + u * window, pw = swing_begin + u * window;
    const Sagittal hip = ankle_to_hip(thigh, shank, interpolate(gait.phase, gait.thigh_pitch, ps),
                                      interpolate(gait.phase, gait.shank_pitch, ps));
    const Sagittal swing = ankle_to_hip(thigh, shank, interpolate(gait.phase, gait.thigh_pitch, pw),
                                        interpolate(gait.phase, gait.shank_pitch, pw));
    human.u[k] = u;
    human.hip_x[k] = hip.x;
    human.hip_z[k] = hip.z;
    human.ankle_x[k] = hip.x - swing.x;  // the swing ankle is the hip minus the swing leg's ankle-to-hip
    human.ankle_z[k] = hip.z - swing.z;
  }
  return human;
}

// ---- Constrained least-squares polynomials (method step 2) --------------------------------------

// d^order/ds^order of (1, s, s^2, ..., s^kDegree).
Row derivative_row(int order, double s) {
  Row row = Row::Zero();
  for (int j = order; j < kCoefficients; ++j) {
    double factor = 1.0;
    for (int m = 0; m < order; ++m) factor *= j - m;
    row[j] = factor * std::pow(s, j - order);
  }
  return row;
}

// p(s), dp/ds, d2p/ds2 of c[0] + c[1] s + ... + c[kDegree] s^kDegree by Horner's rule (the last
// accumulates p''/2); c is indexable (Coefficients or PhasePolynomial::c).
template <class C>
std::array<double, 3> horner(const C& c, double s) {
  double v = c[kDegree], d = 0.0, half_dd = 0.0;
  for (int j = kDegree - 1; j >= 0; --j) {
    half_dd = half_dd * s + d;
    d = d * s + v;
    v = v * s + c[j];
  }
  return {v, d, 2.0 * half_dd};
}

double value_at(const Coefficients& c, double s) { return horner(c, s)[0]; }

// Linear conditions on the coefficients: conditions * c = values.
struct EndConditions {
  Eigen::MatrixXd rows;
  Eigen::VectorXd values;
  void add(const Row& row, double value) {
    rows.conservativeResize(rows.rows() + 1, kCoefficients);
    rows.bottomRows(1) = row;
    values.conservativeResize(values.size() + 1);
    values(values.size() - 1) = value;
  }
};

// Chaining: p(1) - p(0) = rise and equal slope and curvature at both ends (rise 0: periodic), and
// p(0) = start unless start is NaN (free).
EndConditions chaining(double start, double rise) {
  EndConditions e;
  if (!std::isnan(start)) e.add(derivative_row(0, 0.0), start);
  for (int order = 0; order <= 2; ++order)
    e.add(derivative_row(order, 1.0) - derivative_row(order, 0.0), order == 0 ? rise : 0.0);
  return e;
}

// Rest to rest: p(0) = from, p(1) = to, zero slope and curvature at both ends.
EndConditions rest_to_rest(double from, double to) {
  EndConditions e;
  for (int order = 0; order <= 2; ++order) {
    e.add(derivative_row(order, 0.0), order == 0 ? from : 0.0);
    e.add(derivative_row(order, 1.0), order == 0 ? to : 0.0);
  }
  return e;
}

// argmin |A c - y| subject to C c = d, A the design matrix of the samples. Null-space method: C^T = Q R,
// c = c0 + N z with c0 = Q1 R1^-T d (so C c0 = d) and N = Q2 (so C N = 0); z by least squares, all by
// Householder QR (no normal equations: the monomials are ill-conditioned enough).
Coefficients fit_with_conditions(const HumanCurve& u, const HumanCurve& y, const EndConditions& e) {
  const Eigen::Index m = e.rows.rows();
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(e.rows.transpose());
  const Eigen::MatrixXd q = qr.householderQ();
  const Eigen::MatrixXd r1 = qr.matrixQR().topRows(m).triangularView<Eigen::Upper>();
  const Coefficients c0 = q.leftCols(m) * r1.transpose().triangularView<Eigen::Lower>().solve(e.values);
  const Eigen::MatrixXd null_space = q.rightCols(kCoefficients - m);
  Eigen::MatrixXd design(kHumanSamples, kCoefficients);
  Eigen::VectorXd target(kHumanSamples);
  for (int k = 0; k < kHumanSamples; ++k) {
    design.row(k) = derivative_row(0, u[k]);
    target(k) = y[k];
  }
  const Eigen::VectorXd z = (design * null_space).colPivHouseholderQr().solve(target - design * c0);
  return c0 + null_space * z;
}

HumanCurve affine(const HumanCurve& y, double offset, double scale) {
  HumanCurve out;
  for (int k = 0; k < kHumanSamples; ++k) out[k] = (y[k] - offset) * scale;
  return out;
}

// Unit shapes of the paths in u = s, and the human scales they were normalised by.
struct UnitShapes {
  Coefficients pelvis_advance, pelvis_rise, swing_advance, swing_lift;
  double human_advance = 0.0;  // X_h: hip travel over single support (m)
  double human_rise = 0.0;     // A_h: range of the drift-free hip height over single support (m)
};

UnitShapes fit_unit_shapes(const HumanPaths& h, const std::string& source) {
  UnitShapes shapes;
  constexpr int last = kHumanSamples - 1;
  shapes.human_advance = h.hip_x[last] - h.hip_x[0];
  const double swing_travel = h.ankle_x[last] - h.ankle_x[0];
  HumanCurve drift_free;
  for (int k = 0; k <= last; ++k) drift_free[k] = h.hip_z[k] - (h.hip_z[0] + (h.hip_z[last] - h.hip_z[0]) * h.u[k]);
  const auto [low, high] = std::minmax_element(drift_free.begin(), drift_free.end());
  shapes.human_rise = *high - *low;
  if (!(shapes.human_advance > 0.0 && swing_travel > 0.0 && shapes.human_rise > 0.0))
    throw ModelError("LegMotion: the gait in " + source +
                     " does not move the hip and swing ankle forward and the hip up and down");

  shapes.pelvis_advance =
      fit_with_conditions(h.u, affine(h.hip_x, h.hip_x[0], 1.0 / shapes.human_advance), chaining(0.0, 1.0));
  shapes.pelvis_rise = fit_with_conditions(h.u, affine(drift_free, 0.0, 1.0 / shapes.human_rise), chaining(NAN, 0.0));
  shapes.swing_advance =
      fit_with_conditions(h.u, affine(h.ankle_x, h.ankle_x[0], 1.0 / swing_travel), rest_to_rest(0.0, 1.0));
  const Coefficients lift = fit_with_conditions(h.u, affine(h.ankle_z, h.ankle_z[last], 1.0), rest_to_rest(0.0, 0.0));
  double peak = 0.0, lowest = 1.0;
  for (int k = 1; k < kCheckSamples - 1; ++k) {
    const double v = value_at(lift, k / double(kCheckSamples - 1));
    peak = std::max(peak, v);
    lowest = std::min(lowest, v);
  }
  // Near the ends the lift is ~ s^3 lift'''(0) / 6 and ~ -(1 - s)^3 lift'''(1) / 6.
  if (!(lowest > 0.0 && derivative_row(3, 0.0).dot(lift) > 0.0 && derivative_row(3, 1.0).dot(lift) < 0.0))
    throw ModelError("LegMotion: the gait in " + source + " gives a swing sole path that touches the ground");
  shapes.swing_lift = lift / peak;
  return shapes;
}

// ---- BopBop's paths (method steps 3 and 4) ------------------------------------------------------

PhasePolynomial scaled(const Coefficients& unit, double scale, double offset) {
  PhasePolynomial p;
  for (int j = 0; j < kCoefficients; ++j) p.c[j] = scale * unit[j];
  p.c[0] += offset;
  return p;
}

// The point of the path (x(s), z(s)) at s, with time derivatives for ds/dt = rate.
PathPoint path_point(const PhasePolynomial& x, const PhasePolynomial& z, double s, double rate) {
  const auto [x0, x1, x2] = horner(x.c, s);
  const auto [z0, z1, z2] = horner(z.c, s);
  return {x0, z0, x1 * rate, z1 * rate, x2 * rate * rate, z2 * rate * rate};
}

// The largest hip height offset h (hip z = h + rise(s)) for which neither leg's hip-ankle distance exceeds
// reach at any phase: h <= z_ankle - rise + sqrt(reach^2 - dx^2) for the support ankle (fixed) and the
// swing ankle (sole + ankle_from_sole).
double hip_height_offset(const PhasePolynomial& hip_x, const PhasePolynomial& rise, const PhasePolynomial& sole_x,
                         const PhasePolynomial& sole_z, Sagittal ankle, double reach, double step_length) {
  double h = INFINITY;
  for (int k = 0; k < kCheckSamples; ++k) {
    const double s = k / double(kCheckSamples - 1);
    const double x = horner(hip_x.c, s)[0], r = horner(rise.c, s)[0];
    const double support_dx = x - ankle.x;
    const double swing_dx = x - horner(sole_x.c, s)[0] - ankle.x;
    if (std::max(std::abs(support_dx), std::abs(swing_dx)) >= reach)
      throw ParameterError("step_length", "step_length = " + number(step_length) +
                                              " m: the legs cannot reach the feet with this LegGeometry");
    h = std::min(h, ankle.z - r + std::sqrt(reach * reach - support_dx * support_dx));
    h = std::min(h, horner(sole_z.c, s)[0] + ankle.z - r + std::sqrt(reach * reach - swing_dx * swing_dx));
  }
  return h;
}

// ---- Inverse kinematics of one leg (method step 5) ----------------------------------------------

// The directions of a leg's shank (ankle to knee) and thigh (knee to hip), u(phi) = (sin phi, cos phi)
// of their absolute pitches, and sin q of the knee flexion q = phi_s - phi_t (u_s x u_t, >= 0).
struct LegDirections {
  double us_x, us_z, ut_x, ut_z, sin_q;
};

// For the hip at p = (x, z) from the ankle, p = l_s u(phi_s) + l_t u(phi_t): the knee lies
// a = (r^2 + l_s^2 - l_t^2) / (2 r) along the ankle-hip line from the ankle (law of cosines) and
// b = sqrt(l_s^2 - a^2) ahead of it (knee flexion phi_s - phi_t >= 0).
// Divisions are by reciprocals (1 / l_s and 1 / l_t given): they cost more than the rest of the leg.
LegDirections leg_directions(double l_t, double l_s, double inv_t, double inv_s, double x, double z) {
  const double r2 = x * x + z * z, r = std::sqrt(r2), inv_r = 1.0 / r;
  const double ex = x * inv_r, ez = z * inv_r;  // unit, ankle to hip; (ez, -ex) points forward of it
  const double a = 0.5 * (r2 + l_s * l_s - l_t * l_t) * inv_r;
  const double b = std::sqrt(l_s * l_s - a * a);
  LegDirections u;
  u.us_x = (a * ex + b * ez) * inv_s, u.us_z = (a * ez - b * ex) * inv_s;    // shank, ankle to knee
  u.ut_x = (x - l_s * u.us_x) * inv_t, u.ut_z = (z - l_s * u.us_z) * inv_t;  // thigh, knee to hip
  u.sin_q = u.us_x * u.ut_z - u.us_z * u.ut_x;
  return u;
}

// First and second time derivatives of a leg's absolute thigh and shank pitches (rad/s, rad/s^2).
struct LegRates {
  double thigh_d, shank_d, thigh_dd, shank_dd;
};

// p' = l_t u'(phi_t) phi_t' + l_s u'(phi_s) phi_s', u' = (cos, -sin); dotting with u(phi_s) and
// u(phi_t) (u(a).u'(b) = sin(a - b)) gives phi_t' = u_s.p' / (l_t sin q), phi_s' = -u_t.p' / (l_s sin q).
// Accelerations: the same with p' replaced by w = p'' + l_t u_t phi_t'^2 + l_s u_s phi_s'^2.
LegRates leg_rates(double l_t, double l_s, double inv_t, double inv_s, const LegDirections& u, const PathPoint& p) {
  const double inv_sin = 1.0 / u.sin_q, k_t = inv_sin * inv_t, k_s = inv_sin * inv_s;
  LegRates leg;
  leg.thigh_d = (u.us_x * p.xd + u.us_z * p.zd) * k_t;
  leg.shank_d = -(u.ut_x * p.xd + u.ut_z * p.zd) * k_s;
  const double t2 = l_t * leg.thigh_d * leg.thigh_d, s2 = l_s * leg.shank_d * leg.shank_d;
  const double wx = p.xdd + t2 * u.ut_x + s2 * u.us_x, wz = p.zdd + t2 * u.ut_z + s2 * u.us_z;
  leg.thigh_dd = (u.us_x * wx + u.us_z * wz) * k_t;
  leg.shank_dd = -(u.ut_x * wx + u.ut_z * wz) * k_s;
  return leg;
}

// URDF angles of a leg with a level pelvis and a flat foot: hip = thigh - pelvis = thigh,
// knee = shank - thigh, ankle = foot - shank = -shank. Their cosines and sines by angle addition,
// from the directions without trigonometry: cos(shank - thigh) = u_s . u_t, sin(shank - thigh) = sin q.
void put_rotations(const LegDirections& u, int hip, int knee, int ankle, LegJoints& out) {
  out.cos_q[hip] = u.ut_z, out.sin_q[hip] = u.ut_x;
  out.cos_q[knee] = u.us_z * u.ut_z + u.us_x * u.ut_x, out.sin_q[knee] = u.sin_q;
  out.cos_q[ankle] = u.us_z, out.sin_q[ankle] = -u.us_x;
}

void put_angles(const LegDirections& u, int hip, int knee, int ankle, LegJoints& out) {
  const double thigh = std::atan2(u.ut_x, u.ut_z), shank = std::atan2(u.us_x, u.us_z);
  out.q[hip] = thigh;
  out.q[knee] = shank - thigh;
  out.q[ankle] = -shank;
}

void put_rates(const LegRates& leg, int hip, int knee, int ankle, LegJoints& out) {
  out.qd[hip] = leg.thigh_d;
  out.qd[knee] = leg.shank_d - leg.thigh_d;
  out.qd[ankle] = -leg.shank_d;
  out.qdd[hip] = leg.thigh_dd;
  out.qdd[knee] = leg.shank_dd - leg.thigh_dd;
  out.qdd[ankle] = -leg.shank_dd;
}

PathPoint minus(const PathPoint& p, const PathPoint& q) {
  return {p.x - q.x, p.z - q.z, p.xd - q.xd, p.zd - q.zd, p.xdd - q.xdd, p.zdd - q.zdd};
}

// ---- Argument checks ----------------------------------------------------------------------------

void check_geometry(const LegGeometry& g) {
  if (!(g.thigh > 0.0 && g.shank > 0.0 && std::isfinite(g.thigh) && std::isfinite(g.shank)))
    throw ModelError("LegMotion: LegGeometry.thigh and .shank must be positive lengths (got " + number(g.thigh) + ", " +
                     number(g.shank) + " m)");
  if (!g.ankle_from_sole.allFinite() || !g.hip_from_pelvis.allFinite())
    throw ModelError("LegMotion: LegGeometry.ankle_from_sole and .hip_from_pelvis must be finite");
}

void check_gait(const HumanGait& gait) {
  const std::size_t n = gait.phase.size();
  const bool increasing = std::adjacent_find(gait.phase.begin(), gait.phase.end(),
                                             [](double a, double b) { return !(b > a); }) == gait.phase.end();
  if (n < 2 || gait.thigh_pitch.size() != n || gait.shank_pitch.size() != n || !increasing ||
      gait.phase.front() != 0.0 || gait.phase.back() != 1.0)
    throw ModelError("LegMotion: HumanGait from '" + gait.source +
                     "' needs equally long phase, thigh_pitch and shank_pitch, phase rising from 0 to 1");
  if (!(gait.contralateral_toe_off > 0.0 &&
        gait.contralateral_toe_off + 1.0 - gait.ipsilateral_toe_off < gait.ipsilateral_toe_off &&
        gait.ipsilateral_toe_off < 1.0))
    throw ModelError("LegMotion: HumanGait from '" + gait.source + "' has toe-off events out of order");
}

const char* const kJointNames[6] = {"support ankle", "support knee", "support hip",
                                    "swing hip",     "swing knee",   "swing ankle"};

// A joint's range [low, high] (rad) as its middle m and half-width w: q is inside when
// cos(q - m) = cos q cos m + sin q sin m >= cos w, for q within pi of m (the inverse kinematics' angles are).
struct JointRange {
  double low, high, cos_middle, sin_middle, cos_half_width;
  JointRange(double lo, double hi)
      : low(lo),
        high(hi),
        cos_middle(std::cos(0.5 * (lo + hi))),
        sin_middle(std::sin(0.5 * (lo + hi))),
        cos_half_width(std::cos(0.5 * (hi - lo))) {}
  bool contains(double cos_q, double sin_q) const {
    return cos_q * cos_middle + sin_q * sin_middle >= cos_half_width;  // false for NaN
  }
};

// Every joint inside its limit at every checked phase, or ParameterError ("step_length") naming the first
// that is not. Checked on cos q and sin q, so the 2001 phases cost no atan2.
void check_joint_limits(const LegMotion& motion) {
  const JointRange ankle(-LegMotion::kAnkleLimit, LegMotion::kAnkleLimit);
  const JointRange knee(LegMotion::kKneeMin, LegMotion::kKneeMax), hip(-LegMotion::kHipLimit, LegMotion::kHipLimit);
  const JointRange* const range[6] = {&ankle, &knee, &hip, &hip, &knee, &ankle};
  LegJoints joints;
  for (int k = 0; k < kCheckSamples; ++k) {
    const double s = k / double(kCheckSamples - 1);
    motion.at(s * motion.step_period(), joints, LegOutput::rotations);
    for (int j = 0; j < 6; ++j) {
      const JointRange& r = *range[j];
      if (r.contains(joints.cos_q[j], joints.sin_q[j])) continue;
      motion.at(s * motion.step_period(), joints);
      throw ParameterError("step_length", "step_length = " + number(motion.step_length()) + " m takes the " +
                                              kJointNames[j] + " to " + number(joints.q[j]) +
                                              " rad at s = " + number(s) + ", outside [" + number(r.low) + ", " +
                                              number(r.high) + "] rad for this LegGeometry");
    }
  }
}

}  // namespace

double LegMotion::min_step_length(const LegGeometry& g) { return kMinLengthPerLeg * (g.thigh + g.shank); }
double LegMotion::max_step_length(const LegGeometry& g) { return kMaxLengthPerLeg * (g.thigh + g.shank); }

LegMotion::LegMotion(const LegGeometry& geometry, const HumanGait& gait, double step_length, double step_period)
    : length_(step_length),
      period_(step_period),
      rate_(1.0 / step_period),
      thigh_(geometry.thigh),
      shank_(geometry.shank),
      inv_thigh_(1.0 / geometry.thigh),
      inv_shank_(1.0 / geometry.shank),
      ankle_x_(geometry.ankle_from_sole.x()),
      ankle_z_(geometry.ankle_from_sole.z()),
      pelvis_to_hip_x_(geometry.hip_from_pelvis.x()),
      pelvis_to_hip_z_(geometry.hip_from_pelvis.z()) {
  check_geometry(geometry);
  check_range("step_length", step_length, {min_step_length(geometry), max_step_length(geometry)}, "m");
  check_range("step_period", step_period, {kMinPeriod, kMaxPeriod}, "s");
  check_gait(gait);

  const UnitShapes unit = fit_unit_shapes(human_paths(gait, thigh_, shank_), gait.source);
  const double L = step_length;
  const double rise = unit.human_rise * (L / unit.human_advance) * (L / unit.human_advance);
  hip_x_ = scaled(unit.pelvis_advance, L, -0.5 * L);
  sole_x_ = scaled(unit.swing_advance, 2.0 * L, -L);
  sole_z_ = scaled(unit.swing_lift, kPeakClearance * (thigh_ + shank_), 0.0);
  hip_z_ = scaled(unit.pelvis_rise, rise, 0.0);
  const double reach =
      std::sqrt(thigh_ * thigh_ + shank_ * shank_ + 2.0 * thigh_ * shank_ * std::cos(kStraightestKnee));
  hip_z_.c[0] += hip_height_offset(hip_x_, hip_z_, sole_x_, sole_z_, {ankle_x_, ankle_z_}, reach, L);
  check_joint_limits(*this);
}

PathPoint LegMotion::hip_path(double t) const { return path_point(hip_x_, hip_z_, t * rate_, rate_); }

PathPoint LegMotion::pelvis(double t) const {
  PathPoint p = hip_path(t);
  p.x -= pelvis_to_hip_x_;  // the pelvis is level: the hip is at the pelvis origin + hip_from_pelvis
  p.z -= pelvis_to_hip_z_;
  return p;
}

PathPoint LegMotion::swing_sole(double t) const { return path_point(sole_x_, sole_z_, t * rate_, rate_); }

void LegMotion::put_leg(const PathPoint& p, int hip, int knee, int ankle, LegOutput what, LegJoints& out) const {
  const LegDirections u = leg_directions(thigh_, shank_, inv_thigh_, inv_shank_, p.x, p.z);
  put_rotations(u, hip, knee, ankle, out);
  if (what == LegOutput::rotations) return;
  if (what == LegOutput::all) put_angles(u, hip, knee, ankle, out);
  put_rates(leg_rates(thigh_, shank_, inv_thigh_, inv_shank_, u, p), hip, knee, ankle, out);
}

void LegMotion::at(double t, LegJoints& out, LegOutput what) const {
  const PathPoint hip = hip_path(t);
  PathPoint swing_ankle = swing_sole(t);  // flat foot: the ankle rides at a fixed offset from the sole
  swing_ankle.x += ankle_x_;
  swing_ankle.z += ankle_z_;
  const PathPoint support_ankle{ankle_x_, ankle_z_, 0.0, 0.0, 0.0, 0.0};
  put_leg(minus(hip, support_ankle), leg_joint::support_hip, leg_joint::support_knee, leg_joint::support_ankle, what,
          out);
  put_leg(minus(hip, swing_ankle), leg_joint::swing_hip, leg_joint::swing_knee, leg_joint::swing_ankle, what, out);
}

}  // namespace bopbop
