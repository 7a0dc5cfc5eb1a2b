// Bodies made from body parameters (engine/body.hpp): the reference body is the committed URDF;
// a geometrically scaled body walks as dynamic similarity predicts (Froude scaling, which the
// solver knows nothing of); bodies that cannot walk are refused with the reason.
#include "engine/body.hpp"
#include "engine/offline_stage.hpp"
#include "engine/urdf.hpp"
#include "reference_robot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>

using namespace bopbop;

namespace {

const std::string kModels = BOPBOP_MODELS_DIR;

const Anthropometry& winter() {
  static const Anthropometry table = load_anthropometry(kModels + "/" + kAnthropometryFile);
  return table;
}

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

Model model_of(const BodyParameters& body) { return model_from_urdf(body_urdf(body, winter()), "test body"); }

// The reference body scaled: height H (m) and mass M (kg), every other proportion Winter's.
BodyParameters scaled(double height, double mass) {
  BodyParameters body;
  body.height = height;
  body.mass = mass;
  return body;
}

// `body` with the reference's human gait data.
Robot robot_of(const BodyParameters& body) { return Robot{model_of(body), test_support::robot().human, {}}; }

// The field a refusal names, or "" when `make` throws no ParameterError.
template <typename F>
std::string refused_field(F make, std::string* message = nullptr) {
  try {
    make();
  } catch (const ParameterError& e) {
    if (message) *message = e.what();
    return e.field();
  }
  return "";
}

TEST(Body, TheReferenceBodyIsTheCommittedUrdfByteForByte) {
  EXPECT_EQ(body_urdf(BodyParameters{}, winter()), file_text(kModels + "/bopbop.urdf"));
}

// Every length scales with H, every mass with M, every inertia with M H^2.
TEST(Body, AScaledBodyIsTheReferenceWithLengthsTimesHAndMassesTimesM) {
  const double lambda = 1.6, mu = 2.0;
  const Model& ref = test_support::model();
  const Model big = model_of(scaled(lambda, 30.0 * mu));
  EXPECT_NEAR(big.mass, 60.0, 1e-9);
  ASSERT_EQ(big.links.size(), ref.links.size());
  for (std::size_t i = 0; i < ref.links.size(); ++i) {
    SCOPED_TRACE(ref.links[i].name);
    EXPECT_NEAR(big.links[i].inertia.mass, mu * ref.links[i].inertia.mass, 1e-9);
    EXPECT_LT((big.links[i].inertia.com - lambda * ref.links[i].inertia.com).norm(), 1e-9);
    EXPECT_LT((big.links[i].inertia.rotational - mu * lambda * lambda * ref.links[i].inertia.rotational).norm(), 1e-9);
  }
  for (std::size_t j = 0; j < ref.joints.size(); ++j)
    EXPECT_LT((big.joints[j].origin.translation() - lambda * ref.joints[j].origin.translation()).norm(), 1e-9);
  EXPECT_NEAR(big.sole.length, lambda * ref.sole.length, 1e-12);
  EXPECT_NEAR(big.sole.width, lambda * ref.sole.width, 1e-12);
}

// Geometric similarity at a matching Froude number v^2 / (g H): lengths L ∝ H, times T ∝ sqrt(H / g)
// (g is the same), so torques ∝ M g H, joint rates ∝ 1 / T and power ∝ M g^1.5 H^0.5. Sampled 301
// times a step, the k-th samples are the same instant of both steps, and none falls on a ZMP
// breakpoint (phases 0.2 and 0.75: samples 60.2 and 225.75), where the torques jump and a sample
// could round to either side. The solver knows nothing of the scaling: it integrates another body
// over another time. Its tolerances (residual 1e-9, integrator 1e-10) bound how far the ratios may
// stray; measured, they agree to better than 1e-9, stated here as 1e-7.
TEST(Body, AFroudeScaledGaitOnAScaledBodyNeedsPowerTimesMTimesSqrtH) {
  const double lambda = 1.6, mu = 2.0, time = std::sqrt(lambda);
  const Robot big = robot_of(scaled(lambda, 30.0 * mu));
  GaitParameters gait;  // the paper's reference, and the same gait scaled
  GaitParameters scaled = gait;
  scaled.step_period *= time;
  scaled.step_length *= lambda;
  for (ZmpSegment& s : scaled.zmp_schedule) s.x *= lambda, s.y *= lambda;
  SolveOptions options;
  options.rate = 301.0 / gait.step_period;
  const Solution ref = solve_gait(test_support::model(), test_support::robot().human, gait, options);
  options.rate = 301.0 / scaled.step_period;
  const Solution sol = solve_gait(big.model, big.human, scaled, options);
  ASSERT_EQ(sol.samples.size(), ref.samples.size());

  const double power = mu * std::sqrt(lambda), torque = mu * lambda, energy = mu * lambda;
  constexpr double kTolerance = 1e-7;  // relative
  EXPECT_NEAR(sol.summary.mean_power / ref.summary.mean_power, power, kTolerance * power);
  EXPECT_NEAR(sol.summary.peak_power / ref.summary.peak_power, power, kTolerance * power);
  EXPECT_NEAR(sol.summary.energy_per_step / ref.summary.energy_per_step, energy, kTolerance * energy);
  EXPECT_NEAR(sol.summary.trunk_pitch_max, ref.summary.trunk_pitch_max, 1e-8);  // rad: angles do not scale
  EXPECT_NEAR(sol.summary.trunk_roll_max, ref.summary.trunk_roll_max, 1e-8);
  double peak_torque = 0.0;
  for (std::size_t k = 0; k < ref.samples.size(); ++k)
    for (int j = 0; j < kActuated; ++j) peak_torque = std::max(peak_torque, std::abs(ref.samples.torque[k][j]));
  for (std::size_t k = 0; k < ref.samples.size(); k += 10)
    for (int j = 0; j < kActuated; ++j) {
      EXPECT_NEAR(sol.samples.q[k][j], ref.samples.q[k][j], 1e-8) << "sample " << k << ", joint " << j;
      EXPECT_NEAR(sol.samples.torque[k][j], torque * ref.samples.torque[k][j], kTolerance * torque * peak_torque)
          << "sample " << k << ", joint " << j;
    }
}

TEST(Body, ASixtyKilogramBodyOfOnePointSixMetresSolvesTheReferenceGait) {
  const Robot body = robot_of(scaled(1.6, 60.0));
  const Solution sol = solve_gait(body.model, body.human, GaitParameters{});
  EXPECT_TRUE(sol.summary.converged);
  EXPECT_LT(sol.summary.zmp_deviation_max, 1e-3);
}

TEST(Body, TheTrunkShareMovesMassFromTheLegsToTheTrunkAndKeepsTheTotal) {
  const Model& ref = test_support::model();
  BodyParameters heavy_trunk;
  heavy_trunk.trunk_mass_share = 0.7;
  const Model m = model_of(heavy_trunk);
  EXPECT_NEAR(m.mass, 30.0, 1e-9);
  EXPECT_NEAR(m.links[static_cast<std::size_t>(m.trunk)].inertia.mass, 0.7 * 30.0, 1e-9);
  const double scale = 0.3 / (1.0 - ref.links[static_cast<std::size_t>(ref.trunk)].inertia.mass / 30.0);
  for (Side s : {Side::right, Side::left}) {
    const auto foot = static_cast<std::size_t>(m.foot[static_cast<std::size_t>(s)]);
    EXPECT_NEAR(m.links[foot].inertia.mass, scale * ref.links[foot].inertia.mass, 1e-9);
  }
}

TEST(Body, FootAndHipsTakeTheirSetSizes) {
  BodyParameters body;
  body.hip_width = 0.14;
  body.foot_length = 0.2;
  body.foot_width = 0.07;
  const Model m = model_of(body);
  EXPECT_NEAR(m.sole.length, 0.2, 1e-12);
  EXPECT_NEAR(m.sole.width, 0.07, 1e-12);
  const Joint& hip = m.joints[hip_of(Side::left)];
  EXPECT_NEAR(2.0 * std::abs(hip.origin.translation().y()), 0.14, 1e-12);
  EXPECT_NE(body_urdf(body, winter()).find("foot length 0.2 m (Winter: 0.152 H)"), std::string::npos);
}

TEST(Body, EveryFieldOutsideItsRangeIsRefusedByName) {
  const auto with = [](auto set) {
    BodyParameters b;
    set(b);
    return [b] { return body_urdf(b, winter()); };
  };
  std::string message;
  EXPECT_EQ(refused_field(with([](BodyParameters& b) { b.height = 3.0; }), &message), "height");
  EXPECT_NE(message.find("between 0.3 and 2.5 m"), std::string::npos) << message;
  EXPECT_EQ(refused_field(with([](BodyParameters& b) { b.mass = -1.0; })), "mass");
  EXPECT_EQ(refused_field(with([](BodyParameters& b) { b.mass = NAN; })), "mass");
  EXPECT_EQ(refused_field(with([](BodyParameters& b) { b.hip_width = 0.5; }), &message), "hip_width");
  EXPECT_NE(message.find("0.04 to 0.3 of the height 1 m"), std::string::npos) << message;
  EXPECT_EQ(refused_field(with([](BodyParameters& b) { b.foot_length = 0.01; })), "foot_length");
  EXPECT_EQ(refused_field(with([](BodyParameters& b) { b.foot_width = INFINITY; })), "foot_width");
  EXPECT_EQ(refused_field(with([](BodyParameters& b) { b.trunk_mass_share = 0.9; })), "trunk_mass_share");
  EXPECT_EQ(refused_field(with([](BodyParameters& b) { b.foot_width = 0.11; }), &message), "foot_width");
  EXPECT_NE(message.find("would overlap"), std::string::npos) << message;
}

// A foot shorter than the ZMP schedule: the schedule's point past the toe is named.
TEST(Body, AFootShorterThanTheScheduleIsRefusedAtTheSolve) {
  BodyParameters body;
  body.foot_length = 0.09;  // the sole reaches 0.045 m ahead of its centre
  const Robot short_feet = robot_of(body);
  GaitParameters gait;
  gait.zmp_schedule.back().x = 0.05;
  std::string message;
  EXPECT_EQ(refused_field([&] { solve_gait(short_feet.model, short_feet.human, gait); }, &message),
            "zmp_schedule[2].x");
  EXPECT_NE(message.find("sole"), std::string::npos) << message;
}

// Hips so wide that keeping the ZMP under the support sole takes more waist roll than the joint
// has: the solve refuses the body with the trunk's joint limits as the reason.
TEST(Body, HipsTooWideForTheZmpToStayInTheSoleAreRefusedWithTheReason) {
  BodyParameters body;
  body.hip_width = 0.3;
  const Robot wide = robot_of(body);
  try {
    solve_gait(wide.model, wide.human, GaitParameters{});
    FAIL() << "hips 0.3 H apart solved";
  } catch (const InfeasibleGait& e) {
    EXPECT_NE(std::string(e.what()).find("limit"), std::string::npos) << e.what();
  }
}

TEST(Body, ANumberInWintersTableThatIsNotOneIsRefusedNamingItsRowAndColumn) {
  const std::string path = ::testing::TempDir() + "anthropometry_bad_number.csv";
  std::string text = file_text(kModels + "/" + kAnthropometryFile);
  const std::string thigh = "thigh,greater trochanter / femoral condyles,0.100,";
  const std::size_t at = text.find(thigh);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, thigh.size(), "thigh,greater trochanter / femoral condyles,ten,");
  std::ofstream(path) << text;
  try {
    load_anthropometry(path);
    FAIL() << "read a thigh mass of 'ten'";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("row 'thigh', column mass_fraction_of_body_mass: 'ten' is not a number"),
              std::string::npos)
        << e.what();
  }
}

TEST(Body, WintersTableWithoutTheFootNotesIsRefusedNamingTheRow) {
  const std::string path = ::testing::TempDir() + "anthropometry_no_notes.csv";
  std::string text = file_text(kModels + "/" + kAnthropometryFile);
  const std::size_t at = text.find("ankle height = ");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 6, "heel");
  std::ofstream(path) << text;
  try {
    load_anthropometry(path);
    FAIL() << "read a table without the ankle height";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("row 'foot' does not state 'ankle height"), std::string::npos) << e.what();
  }
}

}  // namespace
