#pragma once
// Model: what BopBop is (const after loading). Links and joints as the URDF gives them, and the
// support-rooted trees the dynamics run on, one for either support foot (physics.md).
//
// Frames: world x forward, y left, z up. The support-foot frame has its origin at the centre of
// the support foot's sole and axes parallel to the world's. SI units, radians.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace bopbop {

/// A 3-vector: a position (m), a velocity, a force... in the frame its user names.
using Vec3 = Eigen::Vector3d;
/// A 3 x 3 matrix: a rotation or a rotational inertia (kg m^2).
using Mat3 = Eigen::Matrix3d;
/// A rigid transform, translation in m: the pose of a frame in another.
using Pose = Eigen::Isometry3d;
/// A 2-vector: a waist (pitch, roll) quantity, or a point (x, y) on the floor (m).
using Vec2 = Eigen::Vector2d;
/// A 2 x 2 matrix on waist (pitch, roll) quantities.
using Mat2 = Eigen::Matrix2d;

/// Gravity's magnitude (m/s^2); it acts along world -z.
constexpr double kGravity = 9.81;

/// The name of the paper's pen link: massless, on a fixed joint at the top of the trunk.
constexpr const char* kPenLink = "pen";

/// A foot, or the leg it ends; also an index (0, 1) into arrays by side.
enum class Side { right = 0, left = 1 };
/// The other foot.
inline Side other(Side s) { return s == Side::right ? Side::left : Side::right; }
/// "right" or "left".
inline const char* side_name(Side s) { return s == Side::right ? "right" : "left"; }
/// +1 for the right foot, -1 for the left: the sign that mirrors a lateral (y) quantity.
inline double lateral_sign(Side s) { return s == Side::right ? 1.0 : -1.0; }

/// The 8 actuated joints, in the order of every 8-vector of joint quantities (the "actuated order").
enum Actuated : int {
  right_ankle_pitch,
  right_knee_pitch,
  right_hip_pitch,
  left_ankle_pitch,
  left_knee_pitch,
  left_hip_pitch,
  waist_pitch,
  waist_roll,
  kActuated
};
/// Their URDF names, indexed by Actuated.
extern const std::array<const char*, kActuated> kActuatedNames;

/// The leg joints of one side: their indices in the actuated order.
inline int ankle_of(Side s) { return s == Side::right ? right_ankle_pitch : left_ankle_pitch; }
/// See ankle_of().
inline int knee_of(Side s) { return s == Side::right ? right_knee_pitch : left_knee_pitch; }
/// See ankle_of().
inline int hip_of(Side s) { return s == Side::right ? right_hip_pitch : left_hip_pitch; }

/// Mass properties in a frame: mass (kg), centre of mass (m) and rotational inertia about the
/// centre of mass (kg m^2), both expressed in that frame.
struct Inertia {
  double mass = 0.0;               // kg
  Vec3 com = Vec3::Zero();         // m
  Mat3 rotational = Mat3::Zero();  // kg m^2, about com
};

/// A box to draw or collide with: full edge lengths (m), placed in its link's frame.
struct Box {
  Vec3 size = Vec3::Zero();        // m, full edge lengths along the box's x, y, z
  Pose origin = Pose::Identity();  // the box's centre and axes in the link frame
};

/// A URDF link as BopBop keeps it.
struct Link {
  std::string name;
  Inertia inertia;           // in the link frame (zero mass for a massless link)
  std::vector<Box> visuals;  // what the viewer draws
};

/// A URDF revolute joint: child frame = parent frame * origin * rotation(axis, q).
struct Joint {
  std::string name;
  int parent = -1, child = -1;          // link indices
  Pose origin = Pose::Identity();       // the joint frame in the parent link's frame
  Vec3 axis = Vec3::UnitY();            // unit, in the joint frame
  double lower = 0.0, upper = 0.0;      // rad
  double effort = 0.0, velocity = 0.0;  // N m, rad/s (URDF <limit>)
};

/// The foot sole (support polygon): the foot's collision box, its bottom face on the ground.
struct Sole {
  double length = 0.0, width = 0.0;  // m, along x and y of the foot frame
  Vec3 centre = Vec3::Zero();        // m, centre of the sole's bottom face, in the foot link frame
  /// True when (x, y) (m, from the sole centre, along the foot's axes) lies at least `margin` (m)
  /// inside the sole.
  bool contains(double x, double y, double margin = 0.0) const {
    return std::abs(x) <= 0.5 * length - margin && std::abs(y) <= 0.5 * width - margin;
  }
};

/// What the prescribed leg kinematics need of the body: sagittal lengths of one leg and the
/// lateral spacing of the legs (the two legs are mirror images).
struct LegGeometry {
  double thigh = 0.0;                   // hip to knee (m)
  double shank = 0.0;                   // knee to ankle (m)
  Vec3 ankle_from_sole = Vec3::Zero();  // ankle joint seen from the sole centre, flat foot (m)
  double hip_width = 0.0;               // distance between the two hip joints along y (m)
  Vec3 hip_from_pelvis = Vec3::Zero();  // the right hip joint in the pelvis frame (m; left: y mirrored)
};

/// The support-rooted tree (paper 2.1.2: one complex chain whose common support is the floor).
/// Degrees of freedom in topological order: 0 floor roll and 1 floor pitch (the foot-floor
/// pseudo-joints, axes x and y through the sole centre), then the support ankle, knee, hip (the
/// support leg's URDF joints walked backwards), waist pitch, waist roll, swing hip, knee, ankle.
constexpr int kDof = 10;
/// The tree's dofs, in the tree order of every kDof-vector (VecN).
enum TreeDof : int {
  floor_roll,
  floor_pitch,
  support_ankle,
  support_knee,
  support_hip,
  tree_waist_pitch,
  tree_waist_roll,
  swing_hip,
  swing_knee,
  swing_ankle
};

/// Body j of the tree is the body joint j moves. Its frame is the joint frame, rotated by q_j.
struct TreeBody {
  int parent = -1;                       // tree body, -1 for the floor (support-foot frame)
  Pose placement = Pose::Identity();     // joint frame in the parent body frame at q_j = 0 (m)
  Vec3 axis = Vec3::UnitY();             // unit, in the joint frame
  Inertia inertia;                       // in the body frame
  int link = -1;                         // URDF link moved, -1 for the massless floor-roll body
  Pose link_in_body = Pose::Identity();  // that link's frame in the body frame
  int actuated = -1;                     // index in the actuated order, -1 for a pseudo-joint
};

/// One support-rooted tree: the dynamics' view of the robot standing on foot `support`.
struct SupportTree {
  Side support = Side::right;
  std::array<TreeBody, kDof> body;
  std::array<int, kActuated> dof_of;  // tree dof of each actuated joint
  // Children lists are implied: parent < child for every body (topological order).
};

/// Everything BopBop is, from its URDF (load_model()): const after loading.
struct Model {
  std::string
      description;  // the height and mass the body was scaled to (the URDF's bopbop-body line), else "FILE, M kg"
  std::vector<Link> links;
  std::array<Joint, kActuated> joints;  // in the actuated order
  int pelvis = -1, trunk = -1;
  std::array<int, 2> foot{{-1, -1}};  // link index by Side
  Sole sole;                          // the same for both feet (left is the mirror)
  int pen_link = -1;                  // the link carrying the pen frame (the trunk)
  Pose pen = Pose::Identity();        // the pen frame in pen_link's frame (top of the trunk)
  LegGeometry leg;
  double mass = 0.0;                // total (kg)
  std::array<SupportTree, 2> tree;  // by Side

  /// The tree for support foot `s`.
  const SupportTree& support_tree(Side s) const { return tree[static_cast<int>(s)]; }
};

}  // namespace bopbop
