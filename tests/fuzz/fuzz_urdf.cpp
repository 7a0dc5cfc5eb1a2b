// The URDF loader on any text (model_from_urdf, what load_model runs on a file's text): it either
// refuses with a ModelError whose message starts with the source's name, or gives a model the
// physics can use: finite positive masses and sole, unit joint axes, ordered joint limits.
// Anything else thrown is a bug (urdf.hpp promises ModelError).
#include "engine/urdf.hpp"
#include "fuzz_check.hpp"

#include <cmath>
#include <cstdint>
#include <string>

namespace bopbop::fuzz {
namespace {

bool finite_inertia(const Inertia& i) {
  return std::isfinite(i.mass) && i.mass >= 0.0 && i.com.allFinite() && i.rotational.allFinite();
}

void check_model(const Model& model) {
  require(std::isfinite(model.mass) && model.mass > 0.0, "an accepted model has a finite positive mass");
  for (const Link& link : model.links) require(finite_inertia(link.inertia), "every link's inertia is finite");
  const Sole& sole = model.sole;
  require(std::isfinite(sole.length) && sole.length > 0.0 && std::isfinite(sole.width) && sole.width > 0.0,
          "the sole has a finite positive size");
  for (const Joint& joint : model.joints) {
    require(std::abs(joint.axis.norm() - 1.0) < 1e-9, "joint axes are unit vectors");
    require(joint.lower <= joint.upper, "joint limits are ordered");
  }
}

}  // namespace
}  // namespace bopbop::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace bopbop;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Model model;
  try {
    model = model_from_urdf(text, "fuzz.urdf");
  } catch (const ModelError& e) {
    fuzz::require(std::string(e.what()).rfind("fuzz.urdf: ", 0) == 0, "a ModelError starts with the source");
    return 0;
  }
  fuzz::check_model(model);
  return 0;
}
