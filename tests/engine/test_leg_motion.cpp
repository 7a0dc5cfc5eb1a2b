// Prescribed leg kinematics: every constraint of physics.md "Prescribed leg kinematics", proved with a
// forward kinematics written here from the URDF convention (Eigen's rotation about +y), not with the
// inverse kinematics under test.
#include "engine/leg_motion.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace bopbop {
namespace {

const std::string kGaitFile = std::string(BOPBOP_MODELS_DIR) + "/human_gait/derived_right_leg_cycle_101pts.csv";

const HumanGait& gait() {
  static const HumanGait g = load_human_gait(kGaitFile);
  return g;
}

// The shipped 1 m body (models/bopbop.urdf, from Winter's fractions of the height H), or all of it scaled.
LegGeometry body(double scale) {
  LegGeometry g;
  g.thigh = 0.245 * scale;  // Winter: hip (0.530 H) to knee (0.285 H)
  g.shank = 0.246 * scale;  // Winter: knee (0.285 H) to ankle (0.039 H)
  // The sole centre is a quarter of the 0.152 H foot ahead of the ankle (engine/body.cpp), and
  // the ankle is Winter's 0.039 H above the sole.
  g.ankle_from_sole = Vec3(-0.038, 0.0, 0.039) * scale;
  g.hip_width = 0.10 * scale;                         // the URDF's hip_width = 0.1 H
  g.hip_from_pelvis = Vec3(0.0, -0.05 * scale, 0.0);  // the right hip, half the hip width to the right
  return g;
}
constexpr double kPi = 3.14159265358979323846;
constexpr double kHalfSole = 0.076;  // half the foot length, 0.152 H (Winter), per metre of body height
// The data file's gait events, phases of the cycle from this leg's heel strike: the other foot's
// toe-off (single support starts) and this foot's (its swing starts).
constexpr double kOtherToeOff = 0.138, kToeOff = 0.641;
constexpr double kReferenceLength = 0.204, kReferencePeriod = 0.75;  // m, s: the paper's reference gait

// ---- Forward kinematics (independent of the code under test) ------------------------------------
// URDF: child frame = parent frame * R_y(q); absolute pitches add down the chain; a leg link hangs
// along -z of its own frame; the sole centre is the ankle minus R_y(foot) ankle_from_sole.

Vec3 along(double pitch, const Vec3& v) { return Eigen::AngleAxisd(pitch, Vec3::UnitY()) * v; }

struct Leg {
  Vec3 hip, knee, ankle, sole, heel, toe;
  double foot_pitch = 0.0;
};

// From the hip down, for a pelvis of the given pitch.
Leg down_from_hip(const LegGeometry& g, double scale, const Vec3& hip, double pelvis_pitch, double q_hip, double q_knee,
                  double q_ankle) {
  Leg leg;
  const double thigh = pelvis_pitch + q_hip, shank = thigh + q_knee;
  leg.foot_pitch = shank + q_ankle;
  leg.hip = hip;
  leg.knee = hip + along(thigh, Vec3(0, 0, -g.thigh));
  leg.ankle = leg.knee + along(shank, Vec3(0, 0, -g.shank));
  leg.sole = leg.ankle - along(leg.foot_pitch, g.ankle_from_sole);
  leg.toe = leg.sole + along(leg.foot_pitch, Vec3(kHalfSole * scale, 0, 0));
  leg.heel = leg.sole - along(leg.foot_pitch, Vec3(kHalfSole * scale, 0, 0));
  return leg;
}

// From a foot of the given pitch with its sole centre at the origin, up to the hip: the joints walked
// backwards (shank = foot - ankle, thigh = shank - knee, pelvis = thigh - hip).
struct UpChain {
  Vec3 hip;
  double pelvis_pitch = 0.0;
};
UpChain up_from_sole(const LegGeometry& g, double foot_pitch, double q_ankle, double q_knee, double q_hip) {
  const double shank = foot_pitch - q_ankle, thigh = shank - q_knee;
  const Vec3 ankle = along(foot_pitch, g.ankle_from_sole);
  const Vec3 knee = ankle - along(shank, Vec3(0, 0, -g.shank));
  return {knee - along(thigh, Vec3(0, 0, -g.thigh)), thigh - q_hip};
}

using Q6 = Eigen::Matrix<double, 6, 1>;

// The whole chain from the flat, fixed support sole to the swing leg.
Leg swing_leg(const LegGeometry& g, double scale, const Q6& q) {
  const UpChain up = up_from_sole(g, 0.0, q[0], q[1], q[2]);
  return down_from_hip(g, scale, up.hip, up.pelvis_pitch, q[3], q[4], q[5]);
}

// d/dt of the swing sole position through the chain, along qd (a directional derivative of the FK).
Vec3 swing_sole_velocity(const LegGeometry& g, double scale, const Q6& q, const Q6& qd) {
  const double eps = 1e-6;
  return (swing_leg(g, scale, q + eps * qd).sole - swing_leg(g, scale, q - eps * qd).sole) / (2 * eps);
}

Q6 swapped(const Q6& q) { return q.reverse(); }  // (sa, sk, sh, wh, wk, wa) -> the legs' roles exchanged

// ---- Cases across the supported ranges ----------------------------------------------------------

struct Case {
  double scale, length, period;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  for (double scale : {1.0, 1.7}) {  // the shipped body, and one 1.7 m tall
    const LegGeometry g = body(scale);
    for (double length : {LegMotion::min_step_length(g), 0.1 * scale, kReferenceLength * scale, 0.3 * scale,
                          LegMotion::max_step_length(g)})
      for (double period : {LegMotion::kMinPeriod, kReferencePeriod, LegMotion::kMaxPeriod})
        out.push_back({scale, length, period});
  }
  return out;
}

std::string case_name(const testing::TestParamInfo<Case>& info) {
  std::ostringstream name;
  name << "scale" << int(info.param.scale * 10) << "_L" << int(std::lround(info.param.length * 1000)) << "mm_T"
       << int(std::lround(info.param.period * 1000)) << "ms";
  return name.str();
}

class LegMotionCase : public testing::TestWithParam<Case> {
 protected:
  LegMotionCase()
      : geometry_(body(GetParam().scale)), motion_(geometry_, gait(), GetParam().length, GetParam().period) {}

  LegJoints at_phase(double s) const {
    LegJoints j;
    motion_.at(s * motion_.step_period(), j);
    return j;
  }
  double scale() const { return GetParam().scale; }
  double length() const { return GetParam().length; }
  double period() const { return GetParam().period; }

  LegGeometry geometry_;
  LegMotion motion_;
};

constexpr int kGrid = 400;
double phase(int k) { return k / double(kGrid); }

TEST_P(LegMotionCase, SupportFootIsFlatAndStillUnderTheHip) {
  for (int k = 0; k <= kGrid; ++k) {
    const double t = phase(k) * period();
    const LegJoints j = at_phase(phase(k));
    const UpChain up = up_from_sole(geometry_, 0.0, j.q[0], j.q[1], j.q[2]);
    EXPECT_NEAR(j.q[0] + j.q[1] + j.q[2], 0.0, 1e-12) << "support foot pitch + pelvis pitch, s=" << phase(k);
    const PathPoint pelvis = motion_.pelvis(t);
    const Vec3 hip =
        Vec3(pelvis.x, 0, pelvis.z) + Vec3(geometry_.hip_from_pelvis.x(), 0, geometry_.hip_from_pelvis.z());
    EXPECT_LT((up.hip - hip).norm(), 1e-12) << "s=" << phase(k);
    // And back down the same leg from the pelvis path: the sole is at the origin, flat.
    const Leg down = down_from_hip(geometry_, scale(), hip, 0.0, j.q[2], j.q[1], j.q[0]);
    EXPECT_LT(down.sole.norm(), 1e-12) << "s=" << phase(k);
    EXPECT_NEAR(down.foot_pitch, 0.0, 1e-12);
  }
}

TEST_P(LegMotionCase, SwingSoleGoesFromMinusLToPlusLFlatAndAtRest) {
  const double L = length();
  const LegJoints start = at_phase(0.0), end = at_phase(1.0);
  const Leg first = swing_leg(geometry_, scale(), start.q), last = swing_leg(geometry_, scale(), end.q);
  EXPECT_LT((first.sole - Vec3(-L, 0, 0)).norm(), 1e-12);
  EXPECT_LT((last.sole - Vec3(L, 0, 0)).norm(), 1e-12);
  EXPECT_NEAR(first.foot_pitch, 0.0, 1e-12);
  EXPECT_NEAR(last.foot_pitch, 0.0, 1e-12);
  // At rest at both ends: through qd, and by finite differences of FK positions (the path starts and ends
  // like s^3, so a one-sided difference over h is O(h^2)).
  const double v_scale = L / period();
  EXPECT_LT(swing_sole_velocity(geometry_, scale(), start.q, start.qd).norm(), 1e-8 * v_scale);
  EXPECT_LT(swing_sole_velocity(geometry_, scale(), end.q, end.qd).norm(), 1e-8 * v_scale);
  const double h = 1e-4;
  const Vec3 v0 = (swing_leg(geometry_, scale(), at_phase(h).q).sole - first.sole) / (h * period());
  const Vec3 v1 = (last.sole - swing_leg(geometry_, scale(), at_phase(1.0 - h).q).sole) / (h * period());
  EXPECT_LT(v0.norm(), 1e-5 * v_scale);
  EXPECT_LT(v1.norm(), 1e-5 * v_scale);
}

TEST_P(LegMotionCase, SwingFootFollowsItsPathFlatAndClearsTheGround) {
  for (int k = 0; k <= kGrid; ++k) {
    const double t = phase(k) * period();
    const LegJoints j = at_phase(phase(k));
    const Leg swing = swing_leg(geometry_, scale(), j.q);
    const PathPoint sole = motion_.swing_sole(t);
    EXPECT_LT((swing.sole - Vec3(sole.x, 0, sole.z)).norm(), 1e-12) << "s=" << phase(k);
    EXPECT_NEAR(swing.foot_pitch, 0.0, 1e-12);
    // FK velocity through qd (chain from the fixed support foot) equals the path's velocity.
    const Vec3 v = swing_sole_velocity(geometry_, scale(), j.q, j.qd);
    EXPECT_LT((v - Vec3(sole.xd, 0, sole.zd)).norm(), 1e-7 * (1 + Vec3(sole.xd, 0, sole.zd).norm()));
    if (k > 0 && k < kGrid) {
      EXPECT_GT(swing.heel.z(), 0.0) << "s=" << phase(k);
      EXPECT_GT(swing.toe.z(), 0.0) << "s=" << phase(k);
    }
  }
}

TEST_P(LegMotionCase, StepsChainWithTheLegsSwapped) {
  const LegJoints start = at_phase(0.0), end = at_phase(1.0);
  EXPECT_LT((swapped(end.q) - start.q).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((swapped(end.qd) - start.qd).cwiseAbs().maxCoeff(), 1e-9);
  // Zero swing-foot acceleration at lift-off and landing and equal pelvis accelerations: qdd chains too.
  EXPECT_LT((swapped(end.qdd) - start.qdd).cwiseAbs().maxCoeff(), 1e-7 * (1 + start.qdd.cwiseAbs().maxCoeff()));
  // Pelvis midway between the sole centres at both ends, level height.
  const PathPoint p0 = motion_.pelvis(0.0), p1 = motion_.pelvis(period());
  EXPECT_NEAR(p0.x, -0.5 * length(), 1e-12);
  EXPECT_NEAR(p1.x, 0.5 * length(), 1e-12);
  EXPECT_NEAR(p0.z, p1.z, 1e-12);
}

TEST_P(LegMotionCase, RatesAndAccelerationsAreTheDerivatives) {
  const double dt = 1e-5 * period();
  for (int k = 1; k < kGrid; ++k) {
    const double t = phase(k) * period();
    LegJoints before, now, after;
    motion_.at(t - dt, before);
    motion_.at(t, now);
    motion_.at(t + dt, after);
    const Q6 qd_fd = (after.q - before.q) / (2 * dt), qdd_fd = (after.qd - before.qd) / (2 * dt);
    EXPECT_LT((qd_fd - now.qd).cwiseAbs().maxCoeff(), 1e-6 * (1 + now.qd.cwiseAbs().maxCoeff())) << "s=" << phase(k);
    EXPECT_LT((qdd_fd - now.qdd).cwiseAbs().maxCoeff(), 1e-5 * (1 + now.qdd.cwiseAbs().maxCoeff())) << "s=" << phase(k);
  }
}

// C2: on a grid of n phases the largest step of qdd between neighbours shrinks like 1/n; a jump would not.
double largest_qdd_step(const LegMotion& motion, int n) {
  LegJoints previous, current;
  motion.at(0.0, previous);
  double largest = 0.0;
  for (int k = 1; k <= n; ++k) {
    motion.at(k / double(n) * motion.step_period(), current);
    largest = std::max(largest, (current.qdd - previous.qdd).cwiseAbs().maxCoeff());
    previous = current;
  }
  return largest;
}

TEST_P(LegMotionCase, AccelerationsAreContinuous) {
  // Twice the phases: a continuous qdd's largest step halves (0.5, with a margin), a jump's stays.
  const double coarse = largest_qdd_step(motion_, 2000), fine = largest_qdd_step(motion_, 4000);
  EXPECT_LT(fine, 0.55 * coarse);
  LegJoints j;
  double peak = 0.0;
  for (int k = 0; k <= 2000; ++k) {
    motion_.at(k / 2000.0 * period(), j);
    peak = std::max(peak, j.qdd.cwiseAbs().maxCoeff());
  }
  EXPECT_LT(fine, 0.05 * peak);
}

TEST_P(LegMotionCase, JointLimitsHold) {
  for (int k = 0; k <= 4 * kGrid; ++k) {
    const LegJoints j = at_phase(k / (4.0 * kGrid));
    // rad: models/bopbop.urdf's limits, but for the knee's 0.05 rad off the straight leg (the
    // limits of leg_motion.hpp, kAnkleLimit, kKneeMin and kKneeMax, kHipLimit, stated again here).
    for (int ankle : {leg_joint::support_ankle, leg_joint::swing_ankle}) {
      EXPECT_GE(j.q[ankle], -0.8);
      EXPECT_LE(j.q[ankle], 0.8);
    }
    for (int knee : {leg_joint::support_knee, leg_joint::swing_knee}) {
      EXPECT_GE(j.q[knee], 0.05);
      EXPECT_LE(j.q[knee], 2.3);
    }
    for (int hip : {leg_joint::support_hip, leg_joint::swing_hip}) {
      EXPECT_GE(j.q[hip], -1.2);
      EXPECT_LE(j.q[hip], 1.2);
    }
  }
}

TEST_P(LegMotionCase, CosinesAndSinesAreThoseOfTheAngles) {
  for (int k = 0; k <= kGrid; ++k) {
    const LegJoints j = at_phase(phase(k));
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(j.cos_q[i], std::cos(j.q[i]), 1e-14) << "joint " << i << " s=" << phase(k);
      EXPECT_NEAR(j.sin_q[i], std::sin(j.q[i]), 1e-14) << "joint " << i << " s=" << phase(k);
    }
    // Without the angles, the rest is the same and q is left alone.
    LegJoints without;
    without.q.setConstant(7.0);
    motion_.at(phase(k) * period(), without, LegOutput::without_angles);
    EXPECT_EQ(without.q, LegJoints::Vector::Constant(7.0));
    EXPECT_EQ(without.qd, j.qd);
    EXPECT_EQ(without.qdd, j.qdd);
    EXPECT_EQ(without.cos_q, j.cos_q);
    EXPECT_EQ(without.sin_q, j.sin_q);
  }
}

INSTANTIATE_TEST_SUITE_P(AcrossTheSupportedRanges, LegMotionCase, testing::ValuesIn(cases()), case_name);

// ---- Human shape, against the data file read here -----------------------------------------------

// Column `name` of the data file against the phase (0..1).
struct Series {
  std::vector<double> phase, value;
};
Series read_column(const std::string& name) {
  std::ifstream in(kGaitFile);
  std::string line;
  std::vector<std::string> header;
  Series out;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream row(line);
    for (std::string f; std::getline(row, f, ',');) fields.push_back(f);
    if (header.empty()) {
      header = fields;
      continue;
    }
    const auto col = std::find(header.begin(), header.end(), name) - header.begin();
    out.phase.push_back(std::stod(fields[0]) / 100.0);
    out.value.push_back(std::stod(fields[static_cast<std::size_t>(col)]));
  }
  return out;
}

// Phase, within [begin, end] mapped to [0, 1], of the largest and smallest samples.
std::pair<double, double> extremes(const Series& s, double begin, double end) {
  double best = -INFINITY, worst = INFINITY, at_best = 0, at_worst = 0;
  for (std::size_t k = 0; k < s.phase.size(); ++k) {
    if (s.phase[k] < begin || s.phase[k] > end) continue;
    const double u = (s.phase[k] - begin) / (end - begin);
    if (s.value[k] > best) best = s.value[k], at_best = u;
    if (s.value[k] < worst) worst = s.value[k], at_worst = u;
  }
  return {at_best, at_worst};
}

TEST(LegMotionShape, PelvisRisesAndFallsLikeTheHumanPelvis) {
  // Single support of the data's leg: the other toe-off to the other heel strike (13.8 % to 49.7 %),
  // which comes a swing (1 - kToeOff of the cycle, the legs alike) after the other toe-off.
  const double begin = kOtherToeOff, end = begin + 1.0 - kToeOff;
  const auto [human_top, human_bottom] = extremes(read_column("pelvis_height_minus_mean_m"), begin, end);
  EXPECT_NEAR(human_top, 0.5, 0.05);                      // the human data: highest at mid-step ...
  EXPECT_TRUE(human_bottom < 0.1 || human_bottom > 0.9);  // ... lowest at an end
  for (double L : {0.05, kReferenceLength, 0.35}) {       // m: short, the reference, long
    const LegMotion motion(body(1.0), gait(), L, kReferencePeriod);
    double top = -INFINITY, bottom = INFINITY, at_top = 0.0;
    for (int k = 0; k <= 1000; ++k) {
      const double z = motion.pelvis(k / 1000.0 * kReferencePeriod).z;
      if (z > top) top = z, at_top = k / 1000.0;
      bottom = std::min(bottom, z);
    }
    EXPECT_NEAR(at_top, human_top, 0.1) << "L=" << L;
    EXPECT_LT(motion.pelvis(0.0).z - bottom, 0.05 * (top - bottom)) << "L=" << L;  // lowest at the ends
    // The oscillation grows with the step (the hip's arc over the stance foot): over 2 cm on the
    // long step, under 2 mm on the short one.
    if (L > 0.3) {
      EXPECT_GT(top - bottom, 0.02);
    }
    if (L < 0.1) {
      EXPECT_LT(top - bottom, 0.002);
    }
  }
}

TEST(LegMotionShape, SwingFootIsHighestWhenTheHumanSwingKneeIsMostBent) {
  const double begin = kToeOff, end = 1.0;  // the data's leg in swing: toe-off to heel strike
  const double human_peak = extremes(read_column("knee_flexion_deg"), begin, end).first;
  const LegMotion motion(body(1.0), gait(), kReferenceLength, kReferencePeriod);
  double top = -INFINITY, at_top = 0.0;
  for (int k = 0; k <= 1000; ++k) {
    const PathPoint sole = motion.swing_sole(k / 1000.0 * kReferencePeriod);
    if (sole.z > top) top = sole.z, at_top = k / 1000.0;
    EXPECT_GE(sole.xd, -1e-12);  // the swing foot never moves back
  }
  EXPECT_NEAR(at_top, human_peak, 0.1);
  // The stated peak clearance (leg_motion.cpp): 5 % of the leg, thigh + shank.
  EXPECT_NEAR(top, 0.05 * (0.245 + 0.246), 1e-5 * top);
}

TEST(LegMotionShape, ScaledBodyHasTheSameAngles) {
  for (double L : {0.05, kReferenceLength, 0.38}) {  // m: short, the reference, near the longest (0.400 m)
    const LegMotion small(body(1.0), gait(), L, kReferencePeriod), large(body(1.7), gait(), 1.7 * L, kReferencePeriod);
    for (int k = 0; k <= 100; ++k) {
      LegJoints a, b;
      small.at(k / 100.0 * kReferencePeriod, a);
      large.at(k / 100.0 * kReferencePeriod, b);
      EXPECT_LT((a.q - b.q).cwiseAbs().maxCoeff(), 1e-10);
      EXPECT_LT((a.qd - b.qd).cwiseAbs().maxCoeff(), 1e-9);
    }
  }
}

// ---- Arguments and files ------------------------------------------------------------------------

void expect_invalid(double length, double period, const std::string& field) {
  try {
    LegMotion motion(body(1.0), gait(), length, period);
    ADD_FAILURE() << "accepted L=" << length << " T=" << period;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("must be between"), std::string::npos) << e.what();
  }
}

TEST(LegMotionArguments, OutOfRangeLengthOrPeriodIsRefusedByName) {
  // The documented ranges (leg_motion.hpp): 0.0196 m to 0.400 m on the 1 m body, 0.3 s to 2 s.
  const double low = LegMotion::min_step_length(body(1.0)), high = LegMotion::max_step_length(body(1.0));
  EXPECT_LE(low, 0.02);
  EXPECT_GE(high, 0.40);
  expect_invalid(0.5 * low, kReferencePeriod, "step_length");
  expect_invalid(1.01 * high, kReferencePeriod, "step_length");
  expect_invalid(-0.2, kReferencePeriod, "step_length");
  expect_invalid(NAN, kReferencePeriod, "step_length");
  expect_invalid(kReferenceLength, 0.29, "step_period");  // just under kMinPeriod
  expect_invalid(kReferenceLength, 2.01, "step_period");  // just over kMaxPeriod
  expect_invalid(kReferenceLength, 0.0, "step_period");
}

TEST(LegMotionArguments, AJointPastItsLimitIsRefusedNamingTheJointAndTheAngle) {
  // A thigh 1.6 times as long: at 0.8 leg lengths the swing ankle passes -0.8 rad by 0.4 mrad
  // just after lift-off, inside the step (the ankle's -0.80037 rad, by atan2, at s = 0.1875).
  LegGeometry g = body(1.0);
  g.thigh *= 1.6;
  try {
    LegMotion motion(g, gait(), 0.8 * (g.thigh + g.shank), kReferencePeriod);
    ADD_FAILURE() << "accepted a swing ankle past its limit";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.field(), "step_length");
    EXPECT_NE(std::string(e.what()).find("swing ankle to -0.800371 rad at s = 0.1875"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(LegMotion(g, gait(), 0.7 * (g.thigh + g.shank), kReferencePeriod));
}

TEST(HumanGaitFile, LoadsTheShippedCycle) {
  const HumanGait& g = gait();
  ASSERT_EQ(g.phase.size(), 101u);  // 0 % to 100 % of the cycle by 1 %
  EXPECT_DOUBLE_EQ(g.ipsilateral_toe_off, kToeOff);
  EXPECT_DOUBLE_EQ(g.contralateral_toe_off, kOtherToeOff);
  EXPECT_NEAR(g.thigh_pitch[0], -21.1823 * kPi / 180, 1e-12);  // file: thigh 21.18 deg, distal end forward
  EXPECT_NEAR(g.shank_pitch[100], -23.5176 * kPi / 180, 1e-12);
}

// The shipped file with one line replaced (1-based), written to a temporary file.
std::string corrupted_copy(int line_number, const std::string& replacement, const std::string& name) {
  std::ifstream in(kGaitFile);
  std::string path = testing::TempDir() + name;
  std::ofstream out(path);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) out << (n == line_number ? replacement : line) << '\n';
  return path;
}

void expect_refused(const std::string& path, const std::string& where) {
  try {
    load_human_gait(path);
    ADD_FAILURE() << "accepted " << path;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + where), std::string::npos) << e.what();
  }
}

TEST(HumanGaitFile, MalformedContentIsRefusedWithItsLine) {
  // Line 15 is the row for 4 %; line 10 is the header; line 3 states the toe-off events.
  expect_refused(corrupted_copy(15, "4,15.4221,7.4011,-2.4798,abc,16.0803,13.6005,8.0593,-0.0196,0.0599,0.1171,0.0854",
                                "bad_number.csv"),
                 ":15:");
  expect_refused(corrupted_copy(15, "4,15.4221,7.4011", "short_row.csv"), ":15:");
  expect_refused(
      corrupted_copy(15, "2,15.4221,7.4011,-2.4798,23.4814,16.0803,13.6005,8.0593,-0.0196,0.0599,0.1171,0.0854",
                     "not_increasing.csv"),
      ":15:");
  expect_refused(corrupted_copy(10, "pct_gait_cycle,hip_flexion_deg", "bad_header.csv"), ":10:");
  expect_refused(corrupted_copy(3, "# no events here", "no_events.csv"), ": no comment line stating the gait events");
  expect_refused(testing::TempDir() + "does_not_exist.csv", ": cannot open");
}

}  // namespace
}  // namespace bopbop
