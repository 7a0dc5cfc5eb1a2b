#pragma once
// Bodies of Winter's proportions (physics.md "The body"): BopBop's URDF made from a handful of
// body parameters and Winter's anthropometric table (models/anthropometry/anthropometry.csv,
// Winter 2009 Table 4.1 and Fig. 4.1). The reference body (BodyParameters{}) is
// models/bopbop.urdf, byte for byte.
#include "errors.hpp"

#include <optional>
#include <string>

namespace bopbop {

/// One row of Winter's table, its numbers as the CSV writes them (the URDF's comments quote
/// them; "0.50" stays "0.50").
struct WinterSegment {
  std::string name;       // "thigh", "leg (shank)", ...
  std::string endpoints;  // "greater trochanter / femoral condyles"
  std::string mass;       // fraction of the body mass M
  std::string com;        // centre of mass from the proximal end, fraction of the segment length
  std::string rg;         // radius of gyration about the centre of mass, fraction of the length
  std::string length;     // segment length, fraction of the height H ("" when Winter gives none)
  std::string notes;      // the row's notes, where Fig. 4.1 values such as "ankle height = 0.039H" are
};

/// The rows BopBop's links are built from.
struct Anthropometry {
  std::string source;  // the file it was read from
  WinterSegment foot, shank, thigh, pelvis, hat;
  double ankle_height = 0.0, foot_breadth = 0.0;  // fractions of H, from the foot row's notes
};
/// Winter's table in a models folder.
constexpr const char* kAnthropometryFile = "anthropometry/anthropometry.csv";

/// Reads the table: '#' comment lines, a header row, comma-separated rows (a field in double
/// quotes may hold commas).
/// @throws ModelError naming the file, and the row or column, when it cannot be read, lacks a
///   column or one of BopBop's five rows, holds a number that is not one, or its foot row does
///   not state "ankle height = ...H" and "foot breadth = ...H".
Anthropometry load_anthropometry(const std::string& csv_path);

/// A body (api.md "Body"): its height and mass, and what a user may set instead of Winter's
/// proportions. An absent optional takes the reference proportion of the height (or mass), so
/// {height: 1.6, mass: 60} is the reference body scaled.
struct BodyParameters {
  double height = 1.0;                     // m, H: sole to the glenohumeral joint is 0.818 H
  double mass = 30.0;                      // kg, M: the links total M
  std::optional<double> hip_width;         // m, between the hip joints; reference 0.1 H
  std::optional<double> foot_length;       // m, heel to toe; Winter 0.152 H
  std::optional<double> foot_width;        // m; Winter 0.055 H
  std::optional<double> trunk_mass_share;  // fraction of M in the trunk; Winter 0.678 - 0.142

  static constexpr Range kHeight{0.3, 2.5};          // m
  static constexpr Range kMass{1.0, 300.0};          // kg
  static constexpr Range kHipWidth{0.04, 0.3};       // fraction of H
  static constexpr Range kFootLength{0.08, 0.3};     // fraction of H
  static constexpr Range kFootWidth{0.02, 0.12};     // fraction of H
  static constexpr Range kTrunkMassShare{0.2, 0.8};  // fraction of M
};

/// Checks every field against its range (the proportional ones for this height, in m).
/// @throws ParameterError naming the field and its accepted range.
void validate(const BodyParameters& body);

/// The URDF of `body` (validated first): every link's length, mass, centre of mass and inertia
/// from Winter's table, the rest from BopBop's stated design choices; the file's header says
/// which parameters were set instead of Winter's proportions. load_model() reads it.
/// @throws ParameterError as validate(body), and naming foot_width (or hip_width, when the foot
///   width is Winter's) when the feet, side by side under the hips, would overlap.
std::string body_urdf(const BodyParameters& body, const Anthropometry& table);

}  // namespace bopbop
