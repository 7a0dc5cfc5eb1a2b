#include "current_body.hpp"

#include "model_resource.hpp"

#include "engine/solution_io.hpp"
#include "http/message.hpp"

namespace bopbop::api {

using nlohmann::json;

ServedBody served_body(Robot robot, const json& request) {
  ServedBody body;
  body.robot = std::make_shared<const Robot>(std::move(robot));
  body.request = request;
  return body;
}

ServedBody served_body(const json& request, const std::string& models_dir) {
  const bool parameters = request.is_object() && request.contains("parameters");
  const bool urdf = request.is_object() && request.contains("urdf");
  if (!request.is_object() || parameters == urdf || request.size() != 1)
    throw http::ApiError(
        400, "invalid_parameter",
        "the body is {\"parameters\": {height, mass, ...}} or {\"urdf\": \"<robot ...>\"}, one of them",
        parameters ? "urdf" : "parameters");
  if (parameters) {
    const BodyParameters body = body_from_json(request.at("parameters"));
    return served_body(make_robot(models_dir, body), {{"parameters", body_to_json(body)}});
  }
  if (!request.at("urdf").is_string())
    throw http::ApiError(400, "invalid_parameter", "urdf must be the URDF's text, a string", "urdf");
  std::string text = request.at("urdf").get<std::string>();
  return served_body(robot_from_urdf_text(models_dir, text, "the uploaded URDF"), request);
}

json body_json(const ServedBody& body) {
  const Model& model = body.robot->model;
  return {{"revision", body.revision},
          {"parameters", body.request.contains("parameters") ? body.request.at("parameters") : json(nullptr)},
          {"description", model.description},
          {"mass", model.mass},
          {"sole", {{"length", model.sole.length}, {"width", model.sole.width}}},
          {"urdf_bytes", body.robot->urdf.size()}};
}

namespace {

std::shared_ptr<const ServedBody> with_revision(ServedBody body, long revision) {
  body.revision = revision;
  json model = model_to_json(body.robot->model);
  model["revision"] = revision;
  body.model_body = model.dump();
  return std::make_shared<const ServedBody>(std::move(body));
}

}  // namespace

CurrentBody::CurrentBody(ServedBody body) : body_(with_revision(std::move(body), 0)) {}

std::shared_ptr<const ServedBody> CurrentBody::set(ServedBody next) {
  std::lock_guard<std::mutex> lock(mutex_);
  body_ = with_revision(std::move(next), body_->revision + 1);
  return body_;
}

}  // namespace bopbop::api
