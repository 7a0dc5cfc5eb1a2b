#include "urdf.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

namespace bopbop {
namespace {

using Problems = std::vector<std::string>;
using LinkIndex = std::map<std::string, int>;

constexpr const char* kBodyTag = "bopbop-body:";  // the generator's line stating H and M
constexpr double kMirrorTolerance = 1e-9;         // m: the legs and soles are mirror images

std::string join(const std::vector<std::string>& items, const char* separator) {
  std::string text;
  for (const std::string& item : items) text += (text.empty() ? "" : separator) + item;
  return text;
}

std::string name_of(int actuated) { return kActuatedNames[actuated]; }
int side_index(Side s) { return static_cast<int>(s); }

std::string number(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

}  // namespace

// ---- stage 1: the file's text -------------------------------------------------------------------

std::string read_model_file(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) throw ModelError(path + ": no such file");
  if (!std::filesystem::is_regular_file(path, error)) throw ModelError(path + ": not a regular file");
  std::ifstream file(path, std::ios::binary);
  if (!file) throw ModelError(path + ": cannot open the file: " + std::strerror(errno));
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad()) throw ModelError(path + ": cannot read the file: " + std::strerror(errno));
  return text.str();
}

namespace {

// ---- stage 2: well-formed XML, the joints it names ----------------------------------------------

// TinyXML (urdfdom's own parser) gives the line and column that urdfdom's message lacks, and the
// joint names let a URDF that urdfdom refuses (a removed joint leaves two roots) still be told
// which joints are missing.
// urdfdom links parent to child by owning pointers before it checks the tree, so a joint whose
// child is its own parent, or any loop of joints, leaves a cycle it can never free (also when it
// then refuses the file): such a file is refused here, before urdfdom reads it.
void check_no_loops(const std::string& path, const TiXmlElement* robot) {
  std::map<std::string, std::vector<std::string>> children;  // parent link -> child links
  for (const TiXmlElement* joint = robot ? robot->FirstChildElement("joint") : nullptr; joint;
       joint = joint->NextSiblingElement("joint")) {
    const TiXmlElement* parent = joint->FirstChildElement("parent");
    const TiXmlElement* child = joint->FirstChildElement("child");
    const char* from = parent ? parent->Attribute("link") : nullptr;
    const char* to = child ? child->Attribute("link") : nullptr;
    if (from && to) children[from].emplace_back(to);  // a missing one is urdfdom's to name
  }
  // Depth-first from every link: reaching a link still on the path closes a loop.
  std::map<std::string, int> state;  // 1: on the path, 2: done
  std::function<void(const std::string&)> visit = [&](const std::string& link) {
    state[link] = 1;
    const auto out = children.find(link);
    for (const std::string& next : out == children.end() ? std::vector<std::string>() : out->second) {
      if (state[next] == 1) throw ModelError(path + ": the joints make a loop through link " + next);
      if (state[next] == 0) visit(next);
    }
    state[link] = 2;
  };
  for (const auto& entry : children)
    if (state[entry.first] == 0) visit(entry.first);
}

std::set<std::string> joint_names_in_xml(const std::string& path, const std::string& text) {
  TiXmlDocument document;
  document.Parse(text.c_str());
  if (document.Error()) {
    const std::string where = document.ErrorRow() > 0 ? " at line " + std::to_string(document.ErrorRow()) +
                                                            ", column " + std::to_string(document.ErrorCol())
                                                      : std::string();  // an empty document has no position
    throw ModelError(path + ": malformed XML" + where + ": " + document.ErrorDesc());
  }
  std::set<std::string> names;
  const TiXmlElement* robot = document.FirstChildElement("robot");
  check_no_loops(path, robot);
  for (const TiXmlElement* joint = robot ? robot->FirstChildElement("joint") : nullptr; joint;
       joint = joint->NextSiblingElement("joint"))
    if (const char* name = joint->Attribute("name")) names.insert(name);
  return names;
}

// "missing joint(s) a, b; BopBop needs ..." or "" when all 8 are there.
std::string missing_joints(const std::set<std::string>& present) {
  std::vector<std::string> missing, needed;
  for (const char* name : kActuatedNames) {
    needed.emplace_back(name);
    if (!present.count(name)) missing.emplace_back(name);
  }
  if (missing.empty()) return {};
  return "missing joint(s) " + join(missing, ", ") + "; BopBop needs " + join(needed, ", ");
}

// ---- stage 3: urdfdom's model -------------------------------------------------------------------

// urdfdom reports through console_bridge: collect its messages for the ModelError instead.
class UrdfdomLog final : public console_bridge::OutputHandler {
 public:
  UrdfdomLog() { console_bridge::useOutputHandler(this); }
  ~UrdfdomLog() override { console_bridge::restorePreviousOutputHandler(); }
  UrdfdomLog(const UrdfdomLog&) = delete;
  UrdfdomLog& operator=(const UrdfdomLog&) = delete;
  void log(const std::string& text, console_bridge::LogLevel, const char*, int) override { lines.push_back(text); }
  std::vector<std::string> lines;
};

std::mutex urdfdom_log_mutex;  // console_bridge's output handler is process-wide

urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& path, const std::string& text,
                                         const std::set<std::string>& xml_joints) {
  urdf::ModelInterfaceSharedPtr urdf;
  std::vector<std::string> messages;
  {
    std::lock_guard<std::mutex> lock(urdfdom_log_mutex);
    UrdfdomLog log;
    try {
      urdf = urdf::parseURDF(text);
    } catch (const std::exception& e) {
      log.lines.emplace_back(e.what());
    }
    messages = std::move(log.lines);
  }
  if (urdf) return urdf;
  std::string what = path + ": not a valid URDF (urdfdom: " +
                     (messages.empty() ? std::string("no reason given") : join(messages, "; ")) + ")";
  if (const std::string missing = missing_joints(xml_joints); !missing.empty()) what += "; " + missing;
  throw ModelError(what);
}

// ---- stage 4: is it BopBop? (all problems) ------------------------------------------------------

const urdf::Joint* find_joint(const urdf::ModelInterface& urdf, int actuated) {
  return urdf.getJoint(name_of(actuated)).get();
}

const char* joint_type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "of unknown type";
  }
}

void check_joint_types(const urdf::ModelInterface& urdf, Problems& problems) {
  for (int j = 0; j < kActuated; ++j) {
    const urdf::Joint* joint = find_joint(urdf, j);
    if (!joint) continue;  // reported as missing
    if (joint->type != urdf::Joint::REVOLUTE)
      problems.push_back(joint->name + " is " + joint_type_name(joint->type) + ", BopBop needs a revolute joint");
    const auto& a = joint->axis;
    if (a.x * a.x + a.y * a.y + a.z * a.z < 1e-24) problems.push_back(joint->name + " has no axis");
    if (joint->limits && !(joint->limits->lower <= joint->limits->upper))
      problems.push_back(joint->name + " has its lower limit " + number(joint->limits->lower) +
                         " rad above its upper limit " + number(joint->limits->upper) + " rad");
  }
}

// Masses the dynamics can use: none negative (urdfdom takes any number), and some in all.
void check_masses(const urdf::ModelInterface& urdf, Problems& problems) {
  double total = 0.0;
  for (const auto& [name, link] : urdf.links_) {
    if (!link->inertial) continue;
    const double mass = link->inertial->mass;
    if (mass < 0.0)
      problems.push_back("link " + name + " has a negative mass, " + number(mass) + " kg");
    else
      total += mass;
  }
  if (!(total > 0.0)) problems.emplace_back("the links have no mass");
}

// Joint `actuated` must hang from the child (or the parent) link of joint `base`.
void require_parent(const urdf::ModelInterface& urdf, int actuated, int base, bool base_child, Problems& problems) {
  const urdf::Joint* joint = find_joint(urdf, actuated);
  const urdf::Joint* on = find_joint(urdf, base);
  if (!joint || !on) return;  // reported as missing
  const std::string& link = base_child ? on->child_link_name : on->parent_link_name;
  if (joint->parent_link_name != link)
    problems.push_back(joint->name + " hangs from " + joint->parent_link_name + "; BopBop needs it on " + link + " (" +
                       on->name + "'s " + (base_child ? "child" : "parent") + ")");
}

// Pelvis at the root; waist pitch, then roll, to the trunk; on either side hip, knee and ankle.
void check_topology(const urdf::ModelInterface& urdf, Problems& problems) {
  if (const urdf::Joint* pitch = find_joint(urdf, waist_pitch);
      pitch && urdf.getRoot()->name != pitch->parent_link_name)
    problems.push_back("the root link is " + urdf.getRoot()->name + "; BopBop needs " + pitch->parent_link_name +
                       " (waist_pitch's parent, the pelvis)");
  require_parent(urdf, waist_roll, waist_pitch, true, problems);
  for (Side s : {Side::right, Side::left}) {
    require_parent(urdf, hip_of(s), waist_pitch, false, problems);
    require_parent(urdf, knee_of(s), hip_of(s), true, problems);
    require_parent(urdf, ankle_of(s), knee_of(s), true, problems);
  }
}

// The paper's pen at the top of the trunk: a massless link on a fixed joint from the trunk.
void check_pen(const urdf::ModelInterface& urdf, Problems& problems) {
  const urdf::LinkConstSharedPtr pen = urdf.getLink(kPenLink);
  if (!pen) {
    problems.emplace_back(
        "no link \"pen\" (the frame at the top of the trunk: a massless link on a "
        "fixed joint from the trunk)");
    return;
  }
  const urdf::Joint* roll = find_joint(urdf, waist_roll);
  const urdf::Joint* joint = pen->parent_joint.get();
  if (roll && (!joint || joint->type != urdf::Joint::FIXED || joint->parent_link_name != roll->child_link_name))
    problems.push_back("the pen link must hang from the trunk (" + roll->child_link_name +
                       ", waist_roll's child) on a fixed joint");
  if (pen->inertial && pen->inertial->mass != 0.0) problems.emplace_back("the pen link must be massless");
}

// Only the 8 actuated joints and the pen's fixed joint: anything else the trees would not carry.
void check_no_other_joints(const urdf::ModelInterface& urdf, Problems& problems) {
  const urdf::LinkConstSharedPtr pen = urdf.getLink(kPenLink);
  const urdf::Joint* pen_joint = pen ? pen->parent_joint.get() : nullptr;
  std::set<std::string> known(kActuatedNames.begin(), kActuatedNames.end());
  std::vector<std::string> other;
  for (const auto& [name, joint] : urdf.joints_)
    if (!known.count(name) && joint.get() != pen_joint) other.push_back(name);
  if (!other.empty())
    problems.push_back("unexpected joint(s) " + join(other, ", ") +
                       "; BopBop has only its 8 actuated joints and the pen's fixed joint");
}

bool is_unrotated(const urdf::Pose& pose) {
  const urdf::Rotation& r = pose.rotation;
  return std::abs(r.x) + std::abs(r.y) + std::abs(r.z) < 1e-12;
}

// The sole is the foot's collision box, unrotated so that its bottom face is flat in the foot frame.
void check_soles(const urdf::ModelInterface& urdf, Problems& problems) {
  for (Side s : {Side::right, Side::left}) {
    const urdf::Joint* ankle = find_joint(urdf, ankle_of(s));
    if (!ankle) continue;  // reported as missing
    const urdf::LinkConstSharedPtr foot = urdf.getLink(ankle->child_link_name);
    const auto& collisions = foot->collision_array;
    const std::string where = foot->name + " (" + ankle->name + "'s child)";
    if (collisions.size() != 1 || collisions[0]->geometry->type != urdf::Geometry::BOX)
      problems.push_back(where + " needs one collision box, the sole; it has " + std::to_string(collisions.size()) +
                         " collision element(s)" + (collisions.size() == 1 ? ", not a box" : ""));
    else if (!is_unrotated(collisions[0]->origin))
      problems.push_back(where + ": the sole (collision box) must not be rotated");
  }
}

// BopBop draws boxes only.
void check_visuals(const urdf::ModelInterface& urdf, Problems& problems) {
  for (const auto& [name, link] : urdf.links_)
    for (const auto& visual : link->visual_array)
      if (visual->geometry->type != urdf::Geometry::BOX)
        problems.push_back("link " + name + " has a visual that is not a box");
}

void check_structure(const std::string& path, const std::string& text, const urdf::ModelInterface& urdf) {
  Problems problems;
  std::set<std::string> present;
  for (const auto& entry : urdf.joints_) present.insert(entry.first);
  if (const std::string missing = missing_joints(present); !missing.empty()) problems.push_back(missing);
  check_joint_types(urdf, problems);
  check_masses(urdf, problems);
  check_topology(urdf, problems);
  check_no_other_joints(urdf, problems);
  check_pen(urdf, problems);
  check_soles(urdf, problems);
  check_visuals(urdf, problems);
  if (!problems.empty()) throw ModelError(path + ": " + join(problems, "; "));
}

// ---- stage 5: links and joints as Model's -------------------------------------------------------

Vec3 to_vec(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

Pose to_pose(const urdf::Pose& p) {
  Pose pose = Pose::Identity();
  pose.translation() = to_vec(p.position);
  pose.linear() =
      Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  return pose;
}

// URDF gives the tensor in the <inertial> frame (origin o, rotation R): in the link frame the
// centre of mass is o and the tensor R I R^T.
Inertia to_inertia(const urdf::Inertial* inertial) {
  if (!inertial) return {};  // a massless link
  const Pose origin = to_pose(inertial->origin);
  Mat3 tensor;
  tensor << inertial->ixx, inertial->ixy, inertial->ixz, inertial->ixy, inertial->iyy, inertial->iyz, inertial->ixz,
      inertial->iyz, inertial->izz;
  return {inertial->mass, origin.translation(), origin.linear() * tensor * origin.linear().transpose()};
}

Vec3 box_size(const urdf::Geometry& geometry) { return to_vec(static_cast<const urdf::Box&>(geometry).dim); }

std::vector<Box> box_visuals(const urdf::Link& link) {
  std::vector<Box> boxes;
  for (const auto& visual : link.visual_array) boxes.push_back({box_size(*visual->geometry), to_pose(visual->origin)});
  return boxes;
}

// Depth first from the root, so that a parent link comes before its children.
void add_links(const urdf::Link& link, Model& model, LinkIndex& index) {
  index[link.name] = static_cast<int>(model.links.size());
  model.links.push_back({link.name, to_inertia(link.inertial.get()), box_visuals(link)});
  for (const auto& child : link.child_links) add_links(*child, model, index);
}

Joint to_joint(const urdf::Joint& joint, const LinkIndex& index) {
  Joint j;
  j.name = joint.name;
  j.parent = index.at(joint.parent_link_name);
  j.child = index.at(joint.child_link_name);
  j.origin = to_pose(joint.parent_to_joint_origin_transform);
  j.axis = to_vec(joint.axis).normalized();
  j.lower = joint.limits->lower;
  j.upper = joint.limits->upper;
  j.effort = joint.limits->effort;
  j.velocity = joint.limits->velocity;
  return j;
}

// The bottom face of the foot's (unrotated) collision box: half the box height below its centre.
Sole sole_of(const urdf::ModelInterface& urdf, const Model& model, Side s) {
  const urdf::LinkConstSharedPtr foot = urdf.getLink(model.links[model.foot[side_index(s)]].name);
  const urdf::Collision& collision = *foot->collision_array.front();
  const Vec3 size = box_size(*collision.geometry);
  Sole sole;
  sole.length = size.x();
  sole.width = size.y();
  sole.centre = to_vec(collision.origin.position) - Vec3(0.0, 0.0, 0.5 * size.z());
  return sole;
}

// The rest of the "bopbop-body:" line (up to a closing "-->"), e.g.
// "height=1 m mass=30 kg hip_width=0.1 H"; a URDF of one's own without it, "FILE, M kg".
std::string body_description(const std::string& path, const std::string& text, double mass) {
  if (text.find(kBodyTag) == std::string::npos) {
    std::ostringstream out;
    out << std::filesystem::path(path).filename().string() << ", " << mass << " kg";
    return out.str();
  }
  const std::size_t start = text.find(kBodyTag) + std::strlen(kBodyTag);
  const std::string line = text.substr(start, std::min(text.find('\n', start), text.find("-->", start)) - start);
  const std::size_t first = line.find_first_not_of(" \t");
  const std::size_t last = line.find_last_not_of(" \t\r");
  return first == std::string::npos ? std::string() : line.substr(first, last - first + 1);
}

Model assemble(const std::string& path, const urdf::ModelInterface& urdf, const std::string& text) {
  Model model;
  LinkIndex index;
  add_links(*urdf.getRoot(), model, index);
  for (int j = 0; j < kActuated; ++j) model.joints[j] = to_joint(*find_joint(urdf, j), index);
  model.pelvis = model.joints[waist_pitch].parent;
  model.trunk = model.joints[waist_roll].child;
  for (Side s : {Side::right, Side::left}) model.foot[side_index(s)] = model.joints[ankle_of(s)].child;
  model.sole = sole_of(urdf, model, Side::right);
  model.pen_link = model.trunk;
  model.pen = to_pose(urdf.getLink(kPenLink)->parent_joint->parent_to_joint_origin_transform);
  model.mass = total_mass(model.links);
  model.description = body_description(path, text, model.mass);
  return model;
}

// ---- stage 6: the legs are mirror images (y -> -y) ----------------------------------------------

Vec3 mirrored(const Vec3& v) { return {v.x(), -v.y(), v.z()}; }

// Reflection M = diag(1, -1, 1): the mirror image of a pose X is M X M.
Pose mirrored(const Pose& pose) {
  const Eigen::DiagonalMatrix<double, 3> reflect(1.0, -1.0, 1.0);
  Pose image = Pose::Identity();
  image.linear() = reflect * pose.linear() * reflect;
  image.translation() = mirrored(pose.translation());
  return image;
}

// LegGeometry and the shared Sole assume it; the pitch axes stay the same so that q means the
// same on either leg.
void check_mirror(const std::string& path, const Model& model, const Sole& left_sole) {
  Problems problems;
  for (int (*joint_of)(Side) : {hip_of, knee_of, ankle_of}) {
    const Joint& right = model.joints[joint_of(Side::right)];
    const Joint& left = model.joints[joint_of(Side::left)];
    if (!left.origin.isApprox(mirrored(right.origin), kMirrorTolerance) ||
        (left.axis - right.axis).norm() > kMirrorTolerance)
      problems.push_back(left.name + " is not the mirror image of " + right.name +
                         " (origin mirrored in y, same axis)");
  }
  const Sole& right_sole = model.sole;
  if (std::abs(left_sole.length - right_sole.length) > kMirrorTolerance ||
      std::abs(left_sole.width - right_sole.width) > kMirrorTolerance ||
      (left_sole.centre - mirrored(right_sole.centre)).norm() > kMirrorTolerance)
    problems.emplace_back("the left sole (collision box) is not the mirror image of the right one");
  if (!problems.empty()) throw ModelError(path + ": " + join(problems, "; "));
}

LegGeometry leg_geometry(const Model& model) {
  const Vec3 right_hip = model.joints[right_hip_pitch].origin.translation();
  const Vec3 left_hip = model.joints[left_hip_pitch].origin.translation();
  LegGeometry leg;
  leg.thigh = model.joints[right_knee_pitch].origin.translation().norm();
  leg.shank = model.joints[right_ankle_pitch].origin.translation().norm();
  leg.ankle_from_sole = -model.sole.centre;  // flat foot: foot frame parallel to the sole's
  leg.hip_width = std::abs(left_hip.y() - right_hip.y());
  leg.hip_from_pelvis = right_hip;
  return leg;
}

// ---- stage 7: the support-rooted trees (2.1.2) --------------------------------------------------

// The 8 actuated joints in tree order (dofs 2 to 9): the support leg from the foot up, the
// waist, the swing leg from the hip down.
std::array<int, kDof - 2> tree_joints(Side support) {
  const Side swing = other(support);
  return {ankle_of(support), knee_of(support), hip_of(support), waist_pitch,
          waist_roll,        hip_of(swing),    knee_of(swing),  ankle_of(swing)};
}

// A link's mass properties in the frame of the body carrying it, X = link in body:
// com' = X com, I' = R I R^T.
Inertia in_body(const Inertia& link, const Pose& link_in_body) {
  const Mat3 R = link_in_body.linear();
  return {link.mass, link_in_body * link.com, R * link.rotational * R.transpose()};
}

// Where the walk from the support foot has put a URDF link: the tree body carrying it and the
// link frame in that body's frame (body -1: not reached yet).
struct Carrier {
  int body = -1;
  Pose link_in_body = Pose::Identity();
};

// URDF joint `actuated` walked from whichever of its links the walk has reached.
// Parent P reached (C = P O R(a, q)): an ordinary joint, placement = X_P O, axis a, and the
// moved link C is the body frame. Child C reached: P = C R(-a, q) O^-1, so the joint frame is
// C's frame (placement = X_C), the axis is -a, and the moved link P sits at O^-1 in the body;
// q keeps its URDF meaning either way.
TreeBody walk_joint(const Model& model, int actuated, const std::vector<Carrier>& carrier) {
  const Joint& joint = model.joints[actuated];
  const Carrier& at_parent = carrier[joint.parent];
  const Carrier& at_child = carrier[joint.child];
  TreeBody body;
  body.actuated = actuated;
  if (at_parent.body >= 0 && at_child.body < 0) {
    body.parent = at_parent.body;
    body.placement = at_parent.link_in_body * joint.origin;
    body.axis = joint.axis;
    body.link = joint.child;
    body.link_in_body = Pose::Identity();
  } else if (at_child.body >= 0 && at_parent.body < 0) {
    body.parent = at_child.body;
    body.placement = at_child.link_in_body;
    body.axis = -joint.axis;
    body.link = joint.parent;
    body.link_in_body = joint.origin.inverse();
  } else {
    throw std::logic_error(joint.name + " does not continue the walk from the support foot");
  }
  body.inertia = in_body(model.links[body.link].inertia, body.link_in_body);
  return body;
}

// Dofs 0 and 1, the foot-floor pseudo-joints: roll about x (a massless body), then pitch about
// y carrying the support foot, flat with its sole centre at the origin: the foot frame sits at
// -(sole centre) in the support-foot frame.
void add_floor_joints(const Model& model, Side support, SupportTree& tree, std::vector<Carrier>& carrier) {
  TreeBody& roll = tree.body[floor_roll];
  roll.axis = Vec3::UnitX();
  TreeBody& pitch = tree.body[floor_pitch];
  pitch.parent = floor_roll;
  pitch.axis = Vec3::UnitY();
  pitch.link = model.foot[side_index(support)];
  const Vec3 centre(model.sole.centre.x(), lateral_sign(support) * model.sole.centre.y(),
                    model.sole.centre.z());  // the left sole is the right's mirror image
  pitch.link_in_body = Pose(Eigen::Translation3d(-centre));
  pitch.inertia = in_body(model.links[pitch.link].inertia, pitch.link_in_body);
  carrier[pitch.link] = {floor_pitch, pitch.link_in_body};
}

}  // namespace

double total_mass(const std::vector<Link>& links) {
  double mass = 0.0;
  for (const Link& link : links) mass += link.inertia.mass;
  return mass;
}

SupportTree support_tree(const Model& model, Side support) {
  SupportTree tree;
  tree.support = support;
  std::vector<Carrier> carrier(model.links.size());
  add_floor_joints(model, support, tree, carrier);
  const std::array<int, kDof - 2> joints = tree_joints(support);
  for (int dof = support_ankle; dof < kDof; ++dof) {
    tree.body[dof] = walk_joint(model, joints[dof - support_ankle], carrier);
    carrier[tree.body[dof].link] = {dof, tree.body[dof].link_in_body};
    tree.dof_of[tree.body[dof].actuated] = dof;
  }
  return tree;
}

Model load_model(const std::string& urdf_path) { return model_from_urdf(read_model_file(urdf_path), urdf_path); }

Model model_from_urdf(const std::string& text, const std::string& source) {
  const std::set<std::string> xml_joints = joint_names_in_xml(source, text);
  const urdf::ModelInterfaceSharedPtr urdf = parse_urdf(source, text, xml_joints);
  check_structure(source, text, *urdf);
  Model model = assemble(source, *urdf, text);
  check_mirror(source, model, sole_of(*urdf, model, Side::left));
  model.leg = leg_geometry(model);
  for (Side s : {Side::right, Side::left}) model.tree[side_index(s)] = support_tree(model, s);
  return model;
}

}  // namespace bopbop
