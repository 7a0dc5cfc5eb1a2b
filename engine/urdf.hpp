#pragma once
// Model from a URDF file (urdfdom): BopBop's links and joints as the file gives them, checked
// against what BopBop needs, and the support-rooted trees for either foot built from them.
#include "errors.hpp"
#include "model.hpp"

#include <string>

namespace bopbop {

/// The URDF must hold the 8 joints of kActuatedNames (revolute, in BopBop's topology: pelvis
/// root, waist pitch then roll to the trunk, hip-knee-ankle on each side), a massless link
/// "pen" fixed to the trunk, a box collision on each foot (the sole, the same on both feet up to
/// mirroring), mirror-image legs, no negative mass, and no joint whose lower limit is above its
/// upper one. A line "bopbop-body: ..." (what `bopbop body` writes) is the Model's description;
/// without it, the description is the file's name and the total mass. Lengths in m, masses in
/// kg, angles in rad, as URDF has them.
/// @throws ModelError, starting with the path, when the file cannot be read, is not well-formed
///   XML, has a loop of joints, is not a URDF urdfdom accepts, or breaks any of the above (every
///   problem named).
/// @throws std::logic_error if the support-rooted trees cannot be walked after those checks passed
///   (an internal invariant).
Model load_model(const std::string& urdf_path);
/// The links' masses summed (kg): Model::mass. Throws nothing.
double total_mass(const std::vector<Link>& links);
/// The support-rooted tree of `model` for support foot `support` (Model::tree), from its links
/// and joints: what the loader builds, and what a changed copy of the model rebuilds.
/// @throws std::logic_error if the joints cannot be walked from that foot.
SupportTree support_tree(const Model& model, Side support);
/// The whole text of a model file (a URDF, say).
/// @throws ModelError, starting with the path, when it is missing, not a regular file or unreadable.
std::string read_model_file(const std::string& path);
/// The same as load_model() from the URDF's text; `source` (a path, say) starts every ModelError message.
/// @throws ModelError, std::logic_error as load_model() (reading aside).
Model model_from_urdf(const std::string& text, const std::string& source);

}  // namespace bopbop
