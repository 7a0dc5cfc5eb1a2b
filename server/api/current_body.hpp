#pragma once
// The body the server walks (api.md "Body"), changeable while it serves: each job takes the body
// at its start (a shared_ptr, so that a sweep, a solve or a recording finishes on the body it
// began with), and a change swaps it for every later one.
#include "engine/offline_stage.hpp"

#include <nlohmann/json.hpp>

#include <memory>
#include <mutex>
#include <string>

namespace bopbop::api {

/// One body as the server serves it.
struct ServedBody {
  std::shared_ptr<const Robot> robot;
  /// What PUT /api/body takes to make it again, and presets keep: {"parameters": {...}} (Winter's
  /// proportions) or {"urdf": "<robot ...>"} (a user's own).
  nlohmann::json request;
  long revision = 0;       // 0 for the body the server started with, one more at each change (CurrentBody's)
  std::string model_body;  // GET /api/model with the revision, serialised once (CurrentBody's)
};

/// The body `request` asks for (PUT /api/body's form), made with `models_dir`'s Winter table and
/// human gait data; revision 0.
/// @throws ApiError 400 for a request that is neither form (field "parameters" or "urdf");
///   ParameterError naming the body's field and its range (body_urdf()); ModelError naming the
///   uploaded URDF's link or joint at fault (model_from_urdf()).
ServedBody served_body(const nlohmann::json& request, const std::string& models_dir);
/// The body the server started with: `robot` as --body (`parameters`), --urdf or the reference made it.
ServedBody served_body(Robot robot, const nlohmann::json& request);
/// GET /api/body: {revision, parameters (or null for a URDF of one's own), description, mass (kg),
/// sole: {length, width} (m), urdf_bytes}.
nlohmann::json body_json(const ServedBody& body);

class CurrentBody {
 public:
  explicit CurrentBody(ServedBody body);
  /// Any thread: the body now; it stays alive as long as the caller holds it.
  std::shared_ptr<const ServedBody> get() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return body_;
  }
  /// Makes `next` the body, one revision on from the last.
  std::shared_ptr<const ServedBody> set(ServedBody next);

 private:
  mutable std::mutex mutex_;
  std::shared_ptr<const ServedBody> body_;
};

}  // namespace bopbop::api
