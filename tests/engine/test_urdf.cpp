// load_model on models/bopbop.urdf: the body is Winter's table scaled to the stated height and
// mass, the legs are mirror images, and the support-rooted trees move every link exactly as the
// pelvis-rooted URDF chain does. Bad URDFs are refused with a message naming what is wrong.
#include "engine/urdf.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <sstream>

#include <unistd.h>

namespace bopbop {

// Test names and messages say "right"/"left".
void PrintTo(Side s, std::ostream* os) { *os << side_name(s); }

namespace {

const std::string kModels = BOPBOP_MODELS_DIR;
const std::string kUrdf = kModels + "/bopbop.urdf";
constexpr double kTight = 1e-12;

std::string read_text(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

const Model& bopbop() {
  static const Model model = load_model(kUrdf);
  return model;
}

// `text` with the first `from` after the first `after` replaced by `to`.
std::string edited(std::string text, const std::string& from, const std::string& to, const std::string& after = "") {
  const std::size_t at = text.find(from, text.find(after));
  EXPECT_NE(at, std::string::npos) << from << " after " << after;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// A file of this process's own (ctest runs every test as a process of its own, maybe at once).
std::string write_temp(const std::string& name, const std::string& text) {
  std::string path = ::testing::TempDir() + "bopbop_" + name + "_" + std::to_string(::getpid()) + ".urdf";
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// BopBop with rotated joint origins (mirrored on the two legs) and a rotated trunk <inertial>,
// which the committed file does not have: the rotations of the re-rooting and of the inertia
// transforms are then exercised too.
constexpr const char* kRotatedTrunkInertial = "0.3 0.2 0.1";  // roll, pitch, yaw
const Model& rotated_bopbop() {
  static const Model model = [] {
    std::string text = read_text(kUrdf);
    const std::array<std::array<const char*, 2>, 7> rotations = {{{"right_hip_pitch", "0 0 0.1"},
                                                                  {"left_hip_pitch", "0 0 -0.1"},
                                                                  {"right_knee_pitch", "0 0.2 0"},
                                                                  {"left_knee_pitch", "0 0.2 0"},
                                                                  {"right_ankle_pitch", "0 -0.35 0"},
                                                                  {"left_ankle_pitch", "0 -0.35 0"},
                                                                  {"waist_roll", "0.1 0 0"}}};
    for (const auto& [joint, rpy] : rotations)
      text = edited(text, "rpy=\"0 0 0\"", std::string("rpy=\"") + rpy + "\"",
                    std::string("<joint name=\"") + joint + "\"");
    text = edited(text, "rpy=\"0 0 0\"", std::string("rpy=\"") + kRotatedTrunkInertial + "\"", "<link name=\"trunk\">");
    const std::string path = write_temp("rotated", text);
    Model loaded = load_model(path);
    std::filesystem::remove(path);
    return loaded;
  }();
  return model;
}

// ---- the table, read here again -----------------------------------------------------------------

// One CSV line split at commas outside double quotes.
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (char c : line) {
    if (c == '"')
      quoted = !quoted;
    else if (c == ',' && !quoted)
      fields.emplace_back();
    else
      fields.back() += c;
  }
  return fields;
}

// table[segment][column] from models/anthropometry/anthropometry.csv.
using Table = std::map<std::string, std::map<std::string, std::string>>;
Table read_table() {
  std::istringstream text(read_text(kModels + "/anthropometry/anthropometry.csv"));
  std::string line;
  std::vector<std::string> header;
  Table table;
  while (std::getline(text, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> fields = csv_fields(line);
    if (header.empty()) {
      header = fields;
      continue;
    }
    for (std::size_t i = 0; i < fields.size(); ++i) table[fields[0]][header[i]] = fields[i];
  }
  return table;
}

double fraction(const std::string& segment, const std::string& column) {
  static const Table table = read_table();
  return std::stod(table.at(segment).at(column));
}
double mass_fraction(const std::string& segment) { return fraction(segment, "mass_fraction_of_body_mass"); }
double length_fraction(const std::string& segment) { return fraction(segment, "segment_length_fraction_of_height"); }
// Winter Fig. 4.1 fractions of H that the CSV gives in its notes only.
constexpr double kAnkleHeight = 0.039, kFootBreadth = 0.055;

// The body the file says it is scaled to: "height=H m mass=M kg hip_width=W H".
struct Stated {
  double height, mass, hip_width;
};
Stated stated() {
  std::smatch match;
  const std::regex line(R"(height=(\S+) m mass=(\S+) kg hip_width=(\S+) H)");
  EXPECT_TRUE(std::regex_search(bopbop().description, match, line)) << bopbop().description;
  return {std::stod(match[1]), std::stod(match[2]), std::stod(match[3])};
}

int link_index(const std::string& name, const Model& m = bopbop()) {
  const auto& links = m.links;
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].name == name) return static_cast<int>(i);
  ADD_FAILURE() << "no link " << name;
  return -1;
}

// ---- the body itself ----------------------------------------------------------------------------

TEST(urdfBody, TotalMassIsTheStatedMassAndTheTableSum) {
  const Model& m = bopbop();
  const double M = stated().mass;
  EXPECT_NEAR(m.mass, M, 1e-9 * M);
  // HAT (head, arms, trunk, pelvis) and two legs of thigh, shank and foot: the whole body.
  const double table_sum = mass_fraction("HAT (head arms trunk)") +
                           2 * (mass_fraction("thigh") + mass_fraction("leg (shank)") + mass_fraction("foot"));
  EXPECT_NEAR(m.mass, table_sum * M, 1e-9 * M);
  double links = 0.0;
  for (const Link& link : m.links) links += link.inertia.mass;
  EXPECT_NEAR(links, m.mass, 1e-9 * M);
}

TEST(urdfBody, SegmentMassesAreTheTableFractions) {
  const Model& m = bopbop();
  const double M = stated().mass;
  EXPECT_NEAR(m.links[m.pelvis].inertia.mass, mass_fraction("pelvis") * M, kTight);
  EXPECT_NEAR(m.links[m.trunk].inertia.mass, (mass_fraction("HAT (head arms trunk)") - mass_fraction("pelvis")) * M,
              kTight);
  for (const char* side : {"right", "left"}) {
    const std::string s = side;
    EXPECT_NEAR(m.links[link_index(s + "_thigh")].inertia.mass, mass_fraction("thigh") * M, kTight);
    EXPECT_NEAR(m.links[link_index(s + "_shank")].inertia.mass, mass_fraction("leg (shank)") * M, kTight);
    EXPECT_NEAR(m.links[link_index(s + "_foot")].inertia.mass, mass_fraction("foot") * M, kTight);
  }
  EXPECT_EQ(m.links[link_index("waist")].inertia.mass, 0.0);
  EXPECT_EQ(m.links[link_index("pen")].inertia.mass, 0.0);
}

TEST(urdfBody, SegmentLengthsAreTheTableFractionsOfHeight) {
  const Model& m = bopbop();
  const Stated body = stated();
  const double H = body.height;
  EXPECT_NEAR(m.leg.thigh, length_fraction("thigh") * H, kTight);
  EXPECT_NEAR(m.leg.shank, length_fraction("leg (shank)") * H, kTight);
  for (Side s : {Side::right, Side::left}) {
    EXPECT_NEAR(m.joints[knee_of(s)].origin.translation().norm(), length_fraction("thigh") * H, kTight);
    EXPECT_NEAR(m.joints[ankle_of(s)].origin.translation().norm(), length_fraction("leg (shank)") * H, kTight);
  }
  EXPECT_NEAR(m.sole.length, length_fraction("foot") * H, kTight);
  EXPECT_NEAR(m.sole.width, kFootBreadth * H, kTight);
  EXPECT_NEAR(m.sole.centre.z(), -kAnkleHeight * H, kTight);  // the sole, ankle height below
  EXPECT_NEAR(m.leg.ankle_from_sole.z(), kAnkleHeight * H, kTight);
  EXPECT_NEAR(m.leg.hip_width, body.hip_width * H, kTight);
  EXPECT_TRUE(m.leg.hip_from_pelvis.isApprox(Vec3(0, -0.5 * body.hip_width * H, 0), kTight));
  // The pen at glenohumeral height: greater trochanter (the hip line) + 0.288 H.
  const Pose waist = m.joints[waist_pitch].origin * m.joints[waist_roll].origin;
  EXPECT_NEAR((waist * m.pen).translation().z(), length_fraction("HAT (head arms trunk)") * H, kTight);
  EXPECT_EQ(m.pen_link, m.trunk);
}

TEST(urdfBody, HatCentreOfMassIsWintersAboveTheHipLine) {
  const Model& m = bopbop();
  const double H = stated().height;
  const Link& pelvis = m.links[m.pelvis];
  const Link& trunk = m.links[m.trunk];
  const Pose trunk_in_pelvis = m.joints[waist_pitch].origin * m.joints[waist_roll].origin;
  const Vec3 hat_com =
      (pelvis.inertia.mass * pelvis.inertia.com + trunk.inertia.mass * (trunk_in_pelvis * trunk.inertia.com)) /
      (pelvis.inertia.mass + trunk.inertia.mass);
  const double hat_length = length_fraction("HAT (head arms trunk)") * H;
  EXPECT_NEAR(hat_com.z(), fraction("HAT (head arms trunk)", "com_from_proximal_fraction_of_length") * hat_length,
              kTight);
}

// URDF's <inertial> rpy (R = Rz(yaw) Ry(pitch) Rx(roll)) turns the tensor: I_link = R I R^T.
TEST(urdfBody, InertialOriginRotatesTheTensor) {
  const Mat3 R = (Eigen::AngleAxisd(0.1, Vec3::UnitZ()) * Eigen::AngleAxisd(0.2, Vec3::UnitY()) *
                  Eigen::AngleAxisd(0.3, Vec3::UnitX()))
                     .toRotationMatrix();
  const Inertia& plain = bopbop().links[bopbop().trunk].inertia;
  const Inertia& turned = rotated_bopbop().links[rotated_bopbop().trunk].inertia;
  EXPECT_LT((turned.rotational - R * plain.rotational * R.transpose()).cwiseAbs().maxCoeff(), kTight);
  EXPECT_TRUE(turned.com.isApprox(plain.com, kTight));
}

TEST(urdfBody, JointsInTheActuatedOrder) {
  const Model& m = bopbop();
  for (int j = 0; j < kActuated; ++j) {
    EXPECT_EQ(m.joints[j].name, kActuatedNames[j]);
    EXPECT_LT(m.joints[j].lower, m.joints[j].upper);
    EXPECT_GT(m.joints[j].effort, 0.0);
    EXPECT_GT(m.joints[j].velocity, 0.0);
    EXPECT_TRUE(m.joints[j].axis.isApprox(j == waist_roll ? Vec3::UnitX() : Vec3::UnitY()));
  }
  for (Side s : {Side::right, Side::left}) EXPECT_EQ(m.joints[knee_of(s)].lower, 0.0);
  EXPECT_EQ(m.links[m.pelvis].name, "pelvis");
  EXPECT_EQ(m.links[m.trunk].name, "trunk");
  EXPECT_EQ(m.links[m.foot[0]].name, "right_foot");
  EXPECT_EQ(m.links[m.foot[1]].name, "left_foot");
}

Pose rotation(const Vec3& axis, double q) {
  Pose pose = Pose::Identity();
  pose.linear() = Eigen::AngleAxisd(q, axis).toRotationMatrix();
  return pose;
}

// The sign conventions the URDF's header states, checked on the child = parent O R(a, q) rule.
TEST(urdfBody, SignConventionsAreTheFilesOwn) {
  const Model& m = bopbop();
  auto moved = [&](int j, const Vec3& point) {                              // a point of the child link, in the parent
    return (m.joints[j].origin * rotation(m.joints[j].axis, 0.3)) * point;  // any positive angle, rad
  };
  const Vec3 down(0, 0, -0.1), up(0, 0, 0.1), toe(0.1, 0, 0);
  const Pose hip = m.joints[right_hip_pitch].origin, knee = m.joints[right_knee_pitch].origin;
  EXPECT_LT(moved(right_hip_pitch, down).x(), hip.translation().x());    // thigh swings back
  EXPECT_LT(moved(right_knee_pitch, down).x(), knee.translation().x());  // knee flexes
  EXPECT_LT(moved(right_ankle_pitch, toe).z(), m.joints[right_ankle_pitch].origin.translation().z());
  EXPECT_GT(moved(waist_pitch, up).x(), 0.0);  // trunk leans forward
  EXPECT_LT(moved(waist_roll, up).y(), 0.0);   // trunk leans to its right
}

TEST(urdfBody, LeftLegIsTheMirrorOfTheRight) {
  const Model& m = bopbop();
  const Eigen::DiagonalMatrix<double, 3> reflect(1, -1, 1);
  auto mirror = [&](const Pose& p) {
    Pose image = Pose::Identity();
    image.linear() = reflect * p.linear() * reflect;
    image.translation() = reflect * p.translation();
    return image;
  };
  for (int (*joint_of)(Side) : {hip_of, knee_of, ankle_of}) {
    const Joint& r = m.joints[joint_of(Side::right)];
    const Joint& l = m.joints[joint_of(Side::left)];
    EXPECT_TRUE(l.origin.isApprox(mirror(r.origin), kTight)) << l.name;
    EXPECT_TRUE(l.axis.isApprox(r.axis, kTight)) << l.name;
    EXPECT_EQ(l.lower, r.lower);
    EXPECT_EQ(l.upper, r.upper);
    const Link& rl = m.links[r.child];
    const Link& ll = m.links[l.child];
    EXPECT_EQ(ll.inertia.mass, rl.inertia.mass) << ll.name;
    EXPECT_TRUE(ll.inertia.com.isApprox(reflect * rl.inertia.com, kTight)) << ll.name;
    const Mat3 mirrored_inertia = reflect * rl.inertia.rotational * reflect;
    EXPECT_TRUE(ll.inertia.rotational.isApprox(mirrored_inertia, kTight)) << ll.name;
    ASSERT_EQ(ll.visuals.size(), rl.visuals.size());
    for (std::size_t i = 0; i < ll.visuals.size(); ++i) {
      EXPECT_TRUE(ll.visuals[i].size.isApprox(rl.visuals[i].size, kTight));
      EXPECT_TRUE(ll.visuals[i].origin.isApprox(mirror(rl.visuals[i].origin), kTight));
    }
  }
}

// ---- the support-rooted trees -------------------------------------------------------------------

using ActuatedQ = std::array<double, kActuated>;
using TreeQ = std::array<double, kDof>;

// Every link's pose, pelvis-rooted, straight from the URDF joints: child = parent O R(a, q).
std::vector<Pose> urdf_link_poses(const Model& m, const ActuatedQ& q) {
  std::vector<Pose> pose(m.links.size(), Pose::Identity());
  std::vector<bool> placed(m.links.size(), false);
  placed[m.pelvis] = true;
  for (int pass = 0; pass < kActuated; ++pass)
    for (int j = 0; j < kActuated; ++j) {
      const Joint& joint = m.joints[j];
      if (!placed[joint.parent] || placed[joint.child]) continue;
      pose[joint.child] = pose[joint.parent] * joint.origin * rotation(joint.axis, q[j]);
      placed[joint.child] = true;
    }
  const int pen = link_index("pen", m);
  pose[pen] = pose[m.pen_link] * m.pen;
  placed[pen] = true;
  for (std::size_t l = 0; l < placed.size(); ++l) EXPECT_TRUE(placed[l]) << m.links[l].name;
  return pose;
}

// Every body's pose in the support-foot frame: body_j = body_parent placement_j R(axis_j, q_j).
std::array<Pose, kDof> tree_body_poses(const SupportTree& tree, const TreeQ& q) {
  std::array<Pose, kDof> body;
  for (int j = 0; j < kDof; ++j) {
    const TreeBody& b = tree.body[j];
    EXPECT_LT(b.parent, j);  // topological order
    const Pose parent = b.parent < 0 ? Pose::Identity() : body[b.parent];
    body[j] = parent * b.placement * rotation(b.axis, q[j]);
  }
  return body;
}

std::vector<Pose> tree_link_poses(const Model& m, const SupportTree& tree, const TreeQ& q) {
  const std::array<Pose, kDof> body = tree_body_poses(tree, q);
  std::vector<Pose> pose(m.links.size(), Pose::Identity());
  for (int j = 0; j < kDof; ++j)
    if (tree.body[j].link >= 0) pose[tree.body[j].link] = body[j] * tree.body[j].link_in_body;
  pose[link_index("pen", m)] = pose[m.pen_link] * m.pen;
  return pose;
}

TreeQ tree_q(const SupportTree& tree, const ActuatedQ& q, double floor_roll_q, double floor_pitch_q) {
  TreeQ t{};
  t[floor_roll] = floor_roll_q;
  t[floor_pitch] = floor_pitch_q;
  for (int a = 0; a < kActuated; ++a) t[tree.dof_of[a]] = q[a];
  return t;
}

double max_difference(const Pose& a, const Pose& b) { return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff(); }

class UrdfSupportTree : public ::testing::TestWithParam<Side> {
 protected:
  const Model& m = bopbop();
  const SupportTree& tree = m.support_tree(GetParam());
  const int foot = m.foot[static_cast<int>(GetParam())];
};

TEST_P(UrdfSupportTree, OrderAndActuatedIndices) {
  const Side support = GetParam(), swing = other(support);
  EXPECT_EQ(tree.support, support);
  const std::array<int, kDof> expected = {
      -1,          -1,         ankle_of(support), knee_of(support), hip_of(support),
      waist_pitch, waist_roll, hip_of(swing),     knee_of(swing),   ankle_of(swing)};
  for (int j = 0; j < kDof; ++j) {
    EXPECT_EQ(tree.body[j].actuated, expected[j]) << j;
    if (expected[j] >= 0) {
      EXPECT_EQ(tree.dof_of[expected[j]], j);
    }
  }
  EXPECT_EQ(tree.body[floor_roll].parent, -1);
  EXPECT_EQ(tree.body[floor_roll].link, -1);
  EXPECT_TRUE(tree.body[floor_roll].axis.isApprox(Vec3::UnitX()));
  EXPECT_EQ(tree.body[floor_roll].inertia.mass, 0.0);
  EXPECT_EQ(tree.body[floor_pitch].parent, floor_roll);
  EXPECT_TRUE(tree.body[floor_pitch].axis.isApprox(Vec3::UnitY()));
  EXPECT_EQ(tree.body[floor_pitch].link, foot);
  EXPECT_EQ(tree.body[support_hip].link, m.pelvis);
  EXPECT_EQ(tree.body[tree_waist_pitch].parent, support_hip);
  EXPECT_EQ(tree.body[swing_hip].parent, support_hip);
  EXPECT_EQ(tree.body[tree_waist_roll].link, m.trunk);
  EXPECT_EQ(tree.body[swing_ankle].link, m.foot[static_cast<int>(swing)]);
}

// The re-rooting: at random angles the tree moves every link as the URDF chain does, once the
// two are aligned at the support foot.
void expect_tree_moves_links_as_the_urdf(const Model& m, Side support) {
  const SupportTree& tree = m.support_tree(support);
  const int foot = m.foot[static_cast<int>(support)];
  std::mt19937 random(7);
  std::uniform_real_distribution<double> angle(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    ActuatedQ q;
    for (double& qi : q) qi = angle(random);
    const std::vector<Pose> urdf = urdf_link_poses(m, q);
    const std::vector<Pose> tree_pose =
        tree_link_poses(m, tree, tree_q(tree, q, 0.3 * angle(random), 0.3 * angle(random)));
    const Pose align = tree_pose[foot] * urdf[foot].inverse();
    for (std::size_t l = 0; l < m.links.size(); ++l)
      EXPECT_LT(max_difference(align * urdf[l], tree_pose[l]), kTight) << m.links[l].name;
  }
}

TEST_P(UrdfSupportTree, ForwardKinematicsEqualsTheUrdfChain) {
  expect_tree_moves_links_as_the_urdf(bopbop(), GetParam());
  expect_tree_moves_links_as_the_urdf(rotated_bopbop(), GetParam());
}

// Zero angles: the support sole centre at the origin, the foot flat, the pelvis at hip-line
// height (thigh + shank + ankle height) above the support ankle, half the hip width inwards.
TEST_P(UrdfSupportTree, StandingAtZeroAngles) {
  const Side support = GetParam();
  const std::vector<Pose> pose = tree_link_poses(m, tree, TreeQ{});
  const Vec3 sole_centre(m.sole.centre.x(), lateral_sign(support) * m.sole.centre.y(), m.sole.centre.z());
  EXPECT_LT((pose[foot] * sole_centre).norm(), kTight);
  EXPECT_TRUE(pose[foot].linear().isApprox(Mat3::Identity(), kTight));
  const double H = stated().height;
  const Vec3 ankle = pose[foot].translation();
  const Vec3 pelvis = pose[m.pelvis].translation();
  EXPECT_NEAR(pelvis.x(), ankle.x(), kTight);
  EXPECT_NEAR(pelvis.y() - ankle.y(), lateral_sign(support) * 0.5 * m.leg.hip_width, kTight);
  EXPECT_NEAR(pelvis.z(), (length_fraction("thigh") + length_fraction("leg (shank)") + kAnkleHeight) * H, kTight);
  EXPECT_NEAR(ankle.z(), kAnkleHeight * H, kTight);
}

TEST_P(UrdfSupportTree, BodyMassesSumToTheTotal) {
  double mass = 0.0;
  for (const TreeBody& body : tree.body) mass += body.inertia.mass;
  EXPECT_NEAR(mass, stated().mass, 1e-9 * stated().mass);
}

// Mass, centre of mass and rotational inertia (about that centre) of the whole body.
struct WholeBody {
  double mass = 0.0;
  Vec3 com = Vec3::Zero();
  Mat3 inertia = Mat3::Zero();
};
// Sum of (inertia in frame, pose of the frame): I = sum R I_i R^T + m_i (|c|^2 1 - c c^T).
WholeBody whole_body(const std::vector<std::pair<Inertia, Pose>>& parts) {
  WholeBody w;
  for (const auto& [inertia, pose] : parts) {
    w.mass += inertia.mass;
    w.com += inertia.mass * (pose * inertia.com);
  }
  w.com /= w.mass;
  for (const auto& [inertia, pose] : parts) {
    const Vec3 c = pose * inertia.com - w.com;
    const Mat3 R = pose.linear();
    w.inertia += R * inertia.rotational * R.transpose() +
                 inertia.mass * (c.squaredNorm() * Mat3::Identity() - c * c.transpose());
  }
  return w;
}

// The bodies' inertias (moved into body frames) give the whole body's as the links do.
void expect_tree_inertia_is_the_links(const Model& m, Side support) {
  const SupportTree& tree = m.support_tree(support);
  const int foot = m.foot[static_cast<int>(support)];
  const ActuatedQ q = {0.2, 0.5, -0.3, -0.1, 0.9, 0.4, 0.3, -0.2};
  const TreeQ tq = tree_q(tree, q, 0.05, -0.1);
  const std::array<Pose, kDof> body = tree_body_poses(tree, tq);
  const std::vector<Pose> urdf = urdf_link_poses(m, q);
  const Pose align = tree_link_poses(m, tree, tq)[foot] * urdf[foot].inverse();
  std::vector<std::pair<Inertia, Pose>> bodies, links;
  for (int j = 0; j < kDof; ++j) bodies.emplace_back(tree.body[j].inertia, body[j]);
  for (std::size_t l = 0; l < m.links.size(); ++l) links.emplace_back(m.links[l].inertia, align * urdf[l]);
  const WholeBody a = whole_body(bodies), b = whole_body(links);
  EXPECT_NEAR(a.mass, b.mass, kTight);
  EXPECT_LT((a.com - b.com).norm(), kTight);
  EXPECT_LT((a.inertia - b.inertia).cwiseAbs().maxCoeff(), kTight);
}

TEST_P(UrdfSupportTree, BodyInertiasAreTheLinksMoved) {
  expect_tree_inertia_is_the_links(bopbop(), GetParam());
  expect_tree_inertia_is_the_links(rotated_bopbop(), GetParam());
}

INSTANTIATE_TEST_SUITE_P(urdfBothFeet, UrdfSupportTree, ::testing::Values(Side::right, Side::left),
                         [](const auto& side) { return std::string(side_name(side.param)); });

// ---- bad URDFs ----------------------------------------------------------------------------------

// The committed URDF with one edit, written to the test's own temporary file.
class UrdfErrors : public ::testing::Test {
 protected:
  std::string text = read_text(kUrdf);
  std::string path;

  void TearDown() override {
    if (!path.empty()) std::filesystem::remove(path);
  }

  void replace(const std::string& from, const std::string& to, const std::string& after = "") {
    text = edited(text, from, to, after);
  }
  // Erase from the first `start` (searched after `after`) to the end of the next `end`.
  void erase(const std::string& start, const std::string& end, const std::string& after = "") {
    const std::size_t from = text.find(start, text.find(after));
    ASSERT_NE(from, std::string::npos) << start;
    const std::size_t to = text.find(end, from);
    ASSERT_NE(to, std::string::npos) << end;
    text.erase(from, to + end.size() - from);
  }
  // load_model's message on the edited file (fails the test if it loads).
  std::string error() {
    path = write_temp(::testing::UnitTest::GetInstance()->current_test_info()->name(), text);
    try {
      load_model(path);
    } catch (const ModelError& e) {
      return e.what();
    }
    ADD_FAILURE() << "loaded";
    return {};
  }
};

#define EXPECT_CONTAINS(haystack, needle) EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

TEST_F(UrdfErrors, TheUnchangedCopyLoads) {
  path = write_temp("unchanged", text);
  EXPECT_NO_THROW(load_model(path));
}

TEST_F(UrdfErrors, MissingFileNamesThePath) {
  path = ::testing::TempDir() + "no_such_dir/bopbop.urdf";
  try {
    load_model(path);
    FAIL() << "loaded";
  } catch (const ModelError& e) {
    EXPECT_CONTAINS(e.what(), path + ": no such file");
  }
}

TEST_F(UrdfErrors, MalformedXmlSaysWhere) {
  // Cut at a line's end halfway: inside an attribute, TinyXML gives no line, and where half the
  // file falls would depend on the length of its comments.
  text.resize(text.rfind('\n', text.size() / 2) + 1);
  const std::string message = error();
  EXPECT_CONTAINS(message, path + ": malformed XML at line");
}

// A removed joint leaves its child a second root, which urdfdom refuses; the message still
// names every missing joint.
TEST_F(UrdfErrors, RemovedAndRenamedJointsAreNamed) {
  erase("<joint name=\"left_knee_pitch\"", "</joint>");
  replace("name=\"waist_roll\"", "name=\"waist_yaw\"");
  const std::string message = error();
  EXPECT_CONTAINS(message, path + ":");
  EXPECT_CONTAINS(message,
                  "missing joint(s) left_knee_pitch, waist_roll; BopBop needs "
                  "right_ankle_pitch, right_knee_pitch, right_hip_pitch");
}

TEST_F(UrdfErrors, RenamedJointIsMissingAndUnexpected) {
  replace("name=\"waist_roll\"", "name=\"waist_yaw\"");
  const std::string message = error();
  EXPECT_CONTAINS(message, "missing joint(s) waist_roll;");
  EXPECT_CONTAINS(message, "unexpected joint(s) waist_yaw");
}

TEST_F(UrdfErrors, PrismaticJointIsNamed) {
  replace("<joint name=\"left_hip_pitch\" type=\"revolute\">", "<joint name=\"left_hip_pitch\" type=\"prismatic\">");
  EXPECT_CONTAINS(error(), "left_hip_pitch is prismatic, BopBop needs a revolute joint");
}

TEST_F(UrdfErrors, KneeOnTheOtherSidesThighIsNamed) {
  replace("<parent link=\"right_thigh\"/>", "<parent link=\"left_thigh\"/>");
  EXPECT_CONTAINS(error(),
                  "right_knee_pitch hangs from left_thigh; BopBop needs it on "
                  "right_thigh (right_hip_pitch's child)");
}

TEST_F(UrdfErrors, MissingPenIsNamed) {
  erase("<joint name=\"pen_joint\"", "</joint>");
  replace("<link name=\"pen\"/>", "");
  EXPECT_CONTAINS(error(), "no link \"pen\"");
}

TEST_F(UrdfErrors, FootWithoutCollisionIsNamed) {
  erase("<collision>", "</collision>", "<link name=\"right_foot\">");
  EXPECT_CONTAINS(error(), "right_foot (right_ankle_pitch's child) needs one collision box");
}

TEST_F(UrdfErrors, LopsidedLegsAreNamed) {
  replace("<origin xyz=\"0 ", "<origin xyz=\"0.01 ", "<joint name=\"right_ankle_pitch\"");
  EXPECT_CONTAINS(error(), "left_ankle_pitch is not the mirror image of right_ankle_pitch");
}

TEST_F(UrdfErrors, NegativeMassIsNamed) {
  // The trunk's mass in the file: (HAT 0.678 - pelvis 0.142) of the 30 kg body.
  replace("<mass value=\"16.08\"/>", "<mass value=\"-16.08\"/>");
  EXPECT_CONTAINS(error(), "link trunk has a negative mass, -16.08 kg");
}

TEST_F(UrdfErrors, ReversedLimitsAreNamed) {
  // The waist pitch's limits in the file, swapped.
  replace("lower=\"-0.9\" upper=\"0.9\"", "lower=\"0.9\" upper=\"-0.9\"", "<joint name=\"waist_pitch\"");
  EXPECT_CONTAINS(error(), "waist_pitch has its lower limit 0.9 rad above its upper limit -0.9 rad");
}

// urdfdom would keep such a tree as a cycle of owning pointers and never free it.
TEST_F(UrdfErrors, ALoopOfJointsIsRefusedBeforeUrdfdomReadsIt) {
  replace("<parent link=\"right_thigh\"/>", "<parent link=\"right_shank\"/>", "<joint name=\"right_knee_pitch\"");
  EXPECT_CONTAINS(error(), "the joints make a loop through link right_shank");
}

// A URDF of one's own need not say how it was made: it loads, described by its file and mass.
TEST_F(UrdfErrors, WithoutTheBodyLineTheFileLoadsDescribedByItsNameAndMass) {
  replace("bopbop-body:", "body:");
  path = write_temp("own_robot", text);
  const Model own = load_model(path);
  const Model reference = load_model(kUrdf);
  EXPECT_EQ(own.description, std::filesystem::path(path).filename().string() + ", 30 kg");
  EXPECT_NEAR(own.mass, reference.mass, 1e-12);
  EXPECT_NE(reference.description.find("height=1 m mass=30 kg"), std::string::npos) << reference.description;
}

}  // namespace
}  // namespace bopbop
