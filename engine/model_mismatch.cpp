#include "model_mismatch.hpp"

#include "urdf.hpp"

#include <algorithm>
#include <set>

namespace bopbop {

namespace {

Link& named_link(Model& model, const std::string& field, const std::string& name) {
  const auto it = std::find_if(model.links.begin(), model.links.end(), [&](const Link& l) { return l.name == name; });
  if (it == model.links.end()) throw ParameterError(field, field + ": the model has no link '" + name + "'");
  if (!(it->inertia.mass > 0.0)) throw ParameterError(field, field + ": link '" + name + "' has no mass to change");
  return *it;
}

void check_shift(const std::string& field, const Vec3& shift) {
  for (int i = 0; i < 3; ++i) check_range(field + "[" + std::to_string(i) + "]", shift[i], LinkMismatch::kShift, "m");
}

}  // namespace

Model mismatched(const Model& model, const ModelMismatch& mismatch) {
  Model simulated = model;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < mismatch.size(); ++i) {
    const LinkMismatch& m = mismatch[i];
    const std::string field = "mismatch[" + std::to_string(i) + "]";
    if (!seen.insert(m.link).second)
      throw ParameterError(field + ".link", field + ".link: link '" + m.link + "' is named twice");
    Link& link = named_link(simulated, field + ".link", m.link);
    check_range(field + ".mass_scale", m.mass_scale, LinkMismatch::kScale, "");
    check_range(field + ".inertia_scale", m.inertia_scale, LinkMismatch::kScale, "");
    check_shift(field + ".com_shift", m.com_shift);
    link.inertia.mass *= m.mass_scale;
    link.inertia.rotational *= m.inertia_scale;
    link.inertia.com += m.com_shift;
  }
  simulated.mass = total_mass(simulated.links);
  for (Side s : {Side::right, Side::left}) simulated.tree[static_cast<int>(s)] = support_tree(simulated, s);
  return simulated;
}

}  // namespace bopbop
