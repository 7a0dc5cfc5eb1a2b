#include "model_resource.hpp"
#include "resources.hpp"

#include <nlohmann/json.hpp>

namespace bopbop::api {

namespace {

using nlohmann::json;

json vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

// A placement: position (m) and orientation as a unit quaternion (w, x, y, z), as in the frames.
json pose(const Pose& p) {
  const Eigen::Quaterniond q(p.rotation());
  return {{"position", vec(p.translation())}, {"orientation", {q.w(), q.x(), q.y(), q.z()}}};
}

json link_json(const Link& link) {
  json visuals = json::array();
  for (const Box& box : link.visuals)
    visuals.push_back({{"shape", "box"}, {"size", vec(box.size)}, {"origin", pose(box.origin)}});
  json inertia = json::array();
  for (int r = 0; r < 3; ++r)
    inertia.push_back({link.inertia.rotational(r, 0), link.inertia.rotational(r, 1), link.inertia.rotational(r, 2)});
  return {{"name", link.name},
          {"mass", link.inertia.mass},
          {"com", vec(link.inertia.com)},
          {"inertia", inertia},
          {"visuals", visuals}};
}

json joint_json(const Model& model, const Joint& joint) {
  return {{"name", joint.name},
          {"type", "revolute"},
          {"parent", model.links[static_cast<std::size_t>(joint.parent)].name},
          {"child", model.links[static_cast<std::size_t>(joint.child)].name},
          {"origin", pose(joint.origin)},
          {"axis", vec(joint.axis)},
          {"lower", joint.lower},
          {"upper", joint.upper},
          {"effort", joint.effort},
          {"velocity", joint.velocity}};
}

}  // namespace

json model_to_json(const Model& model) {
  json links = json::array(), joints = json::array();
  for (const Link& link : model.links) links.push_back(link_json(link));
  for (const Joint& joint : model.joints) joints.push_back(joint_json(model, joint));
  const auto name = [&model](int index) { return model.links[static_cast<std::size_t>(index)].name; };
  return {{"description", model.description},
          {"frame", "x forward, y left, z up; SI units (m, kg, kg m^2, rad, N m, rad/s)"},
          {"mass", model.mass},
          {"links", links},
          {"joints", joints},
          {"feet", {{"right", name(model.foot[0])}, {"left", name(model.foot[1])}}},
          {"pelvis", name(model.pelvis)},
          {"trunk", name(model.trunk)},
          {"sole", {{"length", model.sole.length}, {"width", model.sole.width}, {"centre", vec(model.sole.centre)}}},
          {"pen", {{"link", name(model.pen_link)}, {"origin", pose(model.pen)}}}};
}

void get_model(ApiContext& context, Call& call) { call.respond(raw_json(context.body.get()->model_body)); }

}  // namespace bopbop::api
