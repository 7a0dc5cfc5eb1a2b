#include "foxglove_channels.hpp"

#include <nlohmann/json.hpp>

namespace bopbop::api {

namespace {

using nlohmann::json;

json number(const std::string& description) { return {{"type", "number"}, {"description", description}}; }
json text(const std::string& description) { return {{"type", "string"}, {"description", description}}; }
json integer(const std::string& description) { return {{"type", "integer"}, {"description", description}}; }

json object(const std::string& title, const std::string& description, json properties) {
  std::vector<std::string> required;
  for (const auto& item : properties.items()) required.push_back(item.key());
  return {{"title", title},
          {"description", description},
          {"type", "object"},
          {"properties", std::move(properties)},
          {"required", required}};
}

json array_of(json items, const std::string& description) {
  return {{"type", "array"}, {"items", std::move(items)}, {"description", description}};
}

// An object of one number in `unit` per name.
json by_name(const std::vector<std::string>& names, const std::string& title, const std::string& unit) {
  json values = json::object();
  for (const std::string& name : names) values[name] = number(unit);
  return object(title, "by joint name", values);
}

json time_schema(const std::string& description) {
  return {{"type", "object"},
          {"title", "time"},
          {"description", description},
          {"properties",
           {{"sec", {{"type", "integer"}, {"minimum", 0}}},
            {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}}},
          {"required", {"sec", "nsec"}}};
}

json vector3(const std::string& title, const std::string& description) {
  return object(title, description, {{"x", number("m")}, {"y", number("m")}, {"z", number("m")}});
}

json quaternion() {
  return object("foxglove.Quaternion", "unit quaternion",
                {{"x", number("x")}, {"y", number("y")}, {"z", number("z")}, {"w", number("w")}});
}

json pose() {
  return object("foxglove.Pose", "a position and an orientation",
                {{"position", vector3("foxglove.Vector3", "m")}, {"orientation", quaternion()}});
}

json color() {
  return object("foxglove.Color", "red, green, blue, alpha, each 0 to 1",
                {{"r", number("0 to 1")}, {"g", number("0 to 1")}, {"b", number("0 to 1")}, {"a", number("0 to 1")}});
}

json transforms_schema() {
  const json transform = object("foxglove.FrameTransform", "a link's frame in its parent's (the URDF's tree)",
                                {{"timestamp", time_schema("simulated time")},
                                 {"parent_frame_id", text("parent link, or world for the pelvis")},
                                 {"child_frame_id", text("link")},
                                 {"translation", vector3("foxglove.Vector3", "m, in the parent frame")},
                                 {"rotation", quaternion()}});
  return object("foxglove.FrameTransforms", "every link's pose, the tree rooted at world",
                {{"transforms", array_of(transform, "one per link")}});
}

json joint_states_schema() {
  const json joint = object("foxglove.JointState", "one actuated joint",
                            {{"name", text("URDF joint name")},
                             {"position", number("rad")},
                             {"velocity", number("rad/s")},
                             {"acceleration", number("rad/s^2")},
                             {"effort", number("N m, the torque applied P_i")}});
  return object("foxglove.JointStates", "the 8 actuated joints, in the actuated order",
                {{"timestamp", time_schema("simulated time")}, {"joints", array_of(joint, "actuated order")}});
}

std::vector<std::string> joint_names(const Model& model) {
  std::vector<std::string> names;
  for (const Joint& joint : model.joints) names.push_back(joint.name);
  return names;
}

json power_schema(const Model& model) {
  const json joints = by_name(joint_names(model), "bopbop.JointPower", "W, P_i qd_i (signed)");
  return object("bopbop.Power", "the power the joints need",
                {{"timestamp", time_schema("simulated time")},
                 {"total", number("W, required: sum |P_i qd_i|")},
                 {"joints", joints}});
}

json scene_update_schema() {
  const json sphere =
      object("foxglove.SpherePrimitive", "a sphere",
             {{"pose", pose()}, {"size", vector3("foxglove.Vector3", "m, diameters")}, {"color", color()}});
  const json cube = object("foxglove.CubePrimitive", "a box",
                           {{"pose", pose()}, {"size", vector3("foxglove.Vector3", "m, edges")}, {"color", color()}});
  const json arrow = object("foxglove.ArrowPrimitive", "an arrow along its pose's x",
                            {{"pose", pose()},
                             {"shaft_length", number("m")},
                             {"shaft_diameter", number("m")},
                             {"head_length", number("m")},
                             {"head_diameter", number("m")},
                             {"color", color()}});
  const json line = object("foxglove.LinePrimitive", "a line strip",
                           {{"type", integer("0: line strip")},
                            {"pose", pose()},
                            {"thickness", number("m")},
                            {"scale_invariant", {{"type", "boolean"}}},
                            {"points", array_of(vector3("foxglove.Point3", "m"), "world frame")},
                            {"color", color()}});
  const json entity = object("foxglove.SceneEntity", "one group of marks",
                             {{"timestamp", time_schema("simulated time")},
                              {"frame_id", text("world")},
                              {"id", text("marks, or pen_trail/N for the Nth quarter second of the pen's trail")},
                              {"lifetime", time_schema("0: until replaced")},
                              {"frame_locked", {{"type", "boolean"}}},
                              {"spheres", array_of(sphere, "the ZMP, the centre of mass on the ground")},
                              {"cubes", array_of(cube, "the support sole")},
                              {"arrows", array_of(arrow, "a push on the trunk, while it acts")},
                              {"lines", array_of(line, "the pen's trail")}});
  const json deletion = object("foxglove.SceneEntityDeletion", "entities removed (after a reset)",
                               {{"timestamp", time_schema("simulated time")},
                                {"type", integer("1: every entity of the topic")},
                                {"id", text("unused")}});
  return object("foxglove.SceneUpdate", "the marks on the ground",
                {{"deletions", array_of(deletion, "after a reset")}, {"entities", array_of(entity, "marks")}});
}

json gait_schema() {
  return object("bopbop.Gait", "the gait walked, as GET /api/gait gives it (docs/api.md)",
                {{"timestamp", time_schema("simulated time it was taken")},
                 {"status", text("walking")},
                 {"step", integer("the step it was taken at")},
                 {"gait", {{"type", "object"}, {"description", "step_period (s), step_length (m), zmp_schedule"}}},
                 {"summary", {{"type", "object"}, {"description", "the solve's summary: powers (W), energy (J)..."}}},
                 {"support_foot", text("right or left")}});
}

json events_schema() {
  return object("foxglove.Log", "an event of the walk",
                {{"timestamp", time_schema("simulated time")},
                 {"level", integer("2 info (step, reset, gait, pause, resume), 3 warning (push), 4 error (tipping)")},
                 {"message", text("what happened")},
                 {"name", text("bopbop/EVENT, EVENT as below")},
                 {"file", text("empty")},
                 {"line", integer("0")},
                 {"event", text("step, push, tipping, reset, gait, pause or resume")},
                 {"step", integer("the step index at the event")}});
}

// An array of exactly `count` numbers.
json numbers(int count, const std::string& description) {
  return {{"type", "array"},
          {"items", {{"type", "number"}}},
          {"minItems", count},
          {"maxItems", count},
          {"description", description}};
}

json triple(const std::string& description) { return numbers(3, description); }

json link_pose() {
  return object("bopbop.LinkPose", "a link's world pose",
                {{"position", triple("m, x y z")}, {"orientation", numbers(4, "unit quaternion w x y z")}});
}

json state_schema(const Model& model) {
  const std::vector<std::string> joints = joint_names(model);
  json poses = json::object();
  for (const Link& link : model.links) poses[link.name] = link_pose();
  return object("bopbop.State", "a state frame of the page's stream, GET /ws (docs/api.md)",
                {{"type", text("state")},
                 {"index", integer("frames since the start or the last reset")},
                 {"time", number("s, simulated")},
                 {"step", integer("the step index")},
                 {"support_foot", text("right or left")},
                 {"paused", {{"type", "boolean"}}},
                 {"speed", number("the speed factor")},
                 {"walk", text("walking, falling or fallen")},
                 {"tipping", {{"type", "boolean"}}},
                 {"q", by_name(joints, "bopbop.JointAngles", "rad")},
                 {"qd", by_name(joints, "bopbop.JointVelocities", "rad/s")},
                 {"torque", by_name(joints, "bopbop.JointTorques", "N m, applied")},
                 {"links", object("bopbop.LinkPoses", "every link's world pose, by name", poses)},
                 {"zmp", triple("m, the ZMP recomputed from the motion")},
                 {"com", triple("m, the centre of mass")},
                 {"pen", triple("m, the pen at the top of the trunk")},
                 {"push", triple("N, world: the push acting on the trunk, 0 0 0 when none")},
                 {"power", number("W, required: sum |P_i qd_i|")},
                 {"joint_power", by_name(joints, "bopbop.JointPower", "W, P_i qd_i (signed)")}});
}

json string_schema() { return object("std_msgs/String", "the URDF text", {{"data", text("the robot's URDF")}}); }

}  // namespace

std::vector<ChannelInfo> foxglove_channels(const Model& model) {
  return {{kRobotDescription, "/robot_description", "std_msgs/String", string_schema(), true},
          {kTransforms, "/tf", "foxglove.FrameTransforms", transforms_schema(), false},
          {kJointStates, "/joint_states", "foxglove.JointStates", joint_states_schema(), false},
          {kPower, "/bopbop/power", "bopbop.Power", power_schema(model), false},
          {kGroundMarks, "/bopbop/zmp", "foxglove.SceneUpdate", scene_update_schema(), false},
          {kGait, "/bopbop/gait", "bopbop.Gait", gait_schema(), true},
          {kEvents, "/bopbop/events", "foxglove.Log", events_schema(), false}};
}

ChannelInfo state_channel(const Model& model) {
  return {kState, "/bopbop/state", "bopbop.State", state_schema(model), false};
}

}  // namespace bopbop::api
