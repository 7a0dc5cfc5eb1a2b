#include "body.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <vector>

namespace bopbop {
namespace {

// ---- Winter's table ------------------------------------------------------------------------------

// One CSV line's fields; a field in double quotes may hold commas ("" inside it is a quote).
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == '"' && quoted && i + 1 < line.size() && line[i + 1] == '"') {
      fields.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.emplace_back();
    } else if (c != '\r') {
      fields.back() += c;
    }
  }
  return fields;
}

using Row = std::map<std::string, std::string>;

std::map<std::string, Row> read_rows(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ModelError(path + ": cannot open Winter's anthropometric table");
  std::vector<std::string> header;
  std::map<std::string, Row> rows;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields = csv_fields(line);
    if (header.empty()) {
      header = std::move(fields);
      continue;
    }
    if (fields.size() != header.size())
      throw ModelError(path + ": line " + std::to_string(number) + " has " + std::to_string(fields.size()) +
                       " fields, the header " + std::to_string(header.size()));
    Row row;
    for (std::size_t i = 0; i < header.size(); ++i) row[header[i]] = fields[i];
    rows[fields[0]] = std::move(row);
  }
  return rows;
}

// Row `segment`'s entry in column `name`, checked to be a number when `number`.
std::string column(const std::string& path, const Row& row, const std::string& segment, const std::string& name,
                   bool number) {
  const auto it = row.find(name);
  if (it == row.end()) throw ModelError(path + ": no column " + name);
  if (number && !parse_number(it->second))
    throw ModelError(path + ": row '" + segment + "', column " + name + ": '" + it->second + "' is not a number");
  return it->second;
}

WinterSegment segment(const std::string& path, const std::map<std::string, Row>& rows, const std::string& name,
                      bool has_length) {
  const auto it = rows.find(name);
  if (it == rows.end()) throw ModelError(path + ": no row '" + name + "'");
  const Row& row = it->second;
  WinterSegment s;
  s.name = name;
  s.endpoints = column(path, row, name, "endpoints_proximal/distal", false);
  s.mass = column(path, row, name, "mass_fraction_of_body_mass", true);
  s.com = column(path, row, name, "com_from_proximal_fraction_of_length", true);
  s.rg = name == "pelvis" ? "" : column(path, row, name, "rg_about_com_fraction_of_length", true);
  s.length = has_length ? column(path, row, name, "segment_length_fraction_of_height", true) : "";
  s.notes = column(path, row, name, "length_definition_and_notes", false);
  return s;
}

// A fraction of H stated in a row's notes as "label = 0.039H" (Fig. 4.1 values).
double note_fraction(const std::string& path, const WinterSegment& s, const std::string& label) {
  std::smatch match;
  if (!std::regex_search(s.notes, match, std::regex(label + R"(\s*=\s*([0-9.]+)H)")))
    throw ModelError(path + ": row '" + s.name + "' does not state '" + label + " = ...H'");
  return *parse_number(match[1].str());
}

double value(const std::string& text) { return *parse_number(text); }

// ---- the body's proportions ----------------------------------------------------------------------

// Design choices, as fractions of H unless stated (Winter gives none of these).
constexpr double kReferenceHipWidth = 0.10;  // hip joint spacing
constexpr double kWaistAboveHip = 0.05;      // waist joints above the hip line: Winter gives no L4-L5 height
constexpr double kPelvisDepth = 0.10;        // pelvis box along x
constexpr double kTrunkDepth = 0.12, kTrunkWidth = 0.18;      // trunk box section (x, y)
constexpr double kThighSection = 0.06, kShankSection = 0.05;  // square section of the leg boxes
constexpr double kAnkleFromHeel = 0.25;                       // foot lengths from the heel to the ankle
constexpr double kMalleolusToMt2 = 0.75;  // foot lengths: Winter's inertial foot segment, malleolus to MT II head
constexpr double kSoleThickness = 0.5;    // ankle heights: thickness of the sole (collision and visual) box
constexpr double kEffortAt30Kg = 30.0;    // N m, scaled with M: nominal
constexpr double kVelocityLimit = 10.0;   // rad/s: nominal
constexpr Range kWaistLimits{-0.9, 0.9}, kHipLimits{-1.2, 1.2}, kKneeLimits{0.0, 2.3}, kAnkleLimits{-0.8, 0.8};  // rad

using Triple = std::array<double, 3>;
constexpr Triple kPitch{0.0, 1.0, 0.0}, kRoll{1.0, 0.0, 0.0};

// 12 significant digits: exact for the table's fractions, free of float noise, stable.
std::string fmt(double x) {
  if (std::abs(x) < 1e-15) x = 0.0;
  char text[32];
  std::snprintf(text, sizeof text, "%.12g", x);
  return text;
}

std::string vec(const Triple& v) { return fmt(v[0]) + " " + fmt(v[1]) + " " + fmt(v[2]); }

// Solid box about its centre: Ixx = m (y^2 + z^2) / 12, and cyclically.
Triple box_inertia(double m, const Triple& size) {
  const auto [x, y, z] = size;
  return {m * (y * y + z * z) / 12, m * (x * x + z * z) / 12, m * (x * x + y * y) / 12};
}

// The lengths (m) and masses (kg) of one body, from its parameters and Winter's fractions.
struct Proportions {
  const Anthropometry& t;
  const BodyParameters& p;
  double H, M, W, waist_z, hat_length, trunk_length, foot_length, ankle_height, foot_breadth, sole_x;
  double leg_scale;  // of every link's mass but the trunk's: 1, or what keeps the total at M with trunk_mass_share

  Proportions(const BodyParameters& body, const Anthropometry& table)
      : t(table),
        p(body),
        H(body.height),
        M(body.mass),
        W(body.hip_width.value_or(kReferenceHipWidth * H)),
        waist_z(kWaistAboveHip * H),
        hat_length(value(table.hat.length) * H),
        trunk_length(hat_length - waist_z),  // waist to glenohumeral height
        foot_length(body.foot_length.value_or(value(table.foot.length) * H)),
        ankle_height(table.ankle_height * H),
        foot_breadth(body.foot_width.value_or(table.foot_breadth * H)),
        sole_x(kAnkleFromHeel * foot_length),  // sole centre ahead of the ankle
        leg_scale(body.trunk_mass_share ? (1 - *body.trunk_mass_share) / (1 - winter_trunk_share()) : 1.0) {}

  double winter_trunk_share() const { return value(t.hat.mass) - value(t.pelvis.mass); }
  double mass_of(const WinterSegment& s) const { return value(s.mass) * M * leg_scale; }
  double length_of(const WinterSegment& s) const { return value(s.length) * H; }
  // Pelvis and trunk together: Winter's HAT, or the set trunk share and the scaled pelvis.
  double hat_mass() const {
    return p.trunk_mass_share ? *p.trunk_mass_share * M + mass_of(t.pelvis) : value(t.hat.mass) * M;
  }
  double trunk_mass() const { return hat_mass() - mass_of(t.pelvis); }
  double total_mass() const { return hat_mass() + 2 * (mass_of(t.thigh) + mass_of(t.shank) + mass_of(t.foot)); }
};

// ---- URDF elements -------------------------------------------------------------------------------

// An XML comment may not hold "--".
std::string comment(const std::string& text, const std::string& indent = "") {
  if (text.find("--") != std::string::npos) throw std::logic_error("a URDF comment holds \"--\": " + text);
  return indent + "<!-- " + text + " -->\n";
}

std::string inertial_xml(double mass, const Triple& com, const Triple& diagonal) {
  return "    <inertial>\n"
         "      <origin xyz=\"" +
         vec(com) +
         "\" rpy=\"0 0 0\"/>\n"
         "      <mass value=\"" +
         fmt(mass) +
         "\"/>\n"
         "      <inertia ixx=\"" +
         fmt(diagonal[0]) + "\" ixy=\"0\" ixz=\"0\" iyy=\"" + fmt(diagonal[1]) + "\" iyz=\"0\" izz=\"" +
         fmt(diagonal[2]) +
         "\"/>\n"
         "    </inertial>\n";
}

std::string box_xml(const std::string& tag, const Triple& centre, const Triple& size) {
  return "    <" + tag +
         ">\n"
         "      <origin xyz=\"" +
         vec(centre) +
         "\" rpy=\"0 0 0\"/>\n"
         "      <geometry><box size=\"" +
         vec(size) +
         "\"/></geometry>\n"
         "    </" +
         tag + ">\n";
}

std::string link_xml(const std::string& name, const std::string& source, const std::string& body = "") {
  const std::string element =
      body.empty() ? "  <link name=\"" + name + "\"/>\n" : "  <link name=\"" + name + "\">\n" + body + "  </link>\n";
  return comment(name + ": " + source, "  ") + element;
}

struct Actuation {
  Triple axis;
  Range limits;  // rad
  double mass;   // kg, the body's: the effort limit scales with it
};

std::string joint_xml(const std::string& name, const std::string& kind, const std::string& parent,
                      const std::string& child, const Triple& origin, const std::optional<Actuation>& actuation = {}) {
  std::string text = "  <joint name=\"" + name + "\" type=\"" + kind + "\">\n";
  text += "    <parent link=\"" + parent + "\"/>\n    <child link=\"" + child + "\"/>\n";
  text += "    <origin xyz=\"" + vec(origin) + "\" rpy=\"0 0 0\"/>\n";
  if (actuation) {
    const double effort = kEffortAt30Kg * actuation->mass / 30.0;
    text += "    <axis xyz=\"" + vec(actuation->axis) + "\"/>\n";
    text += "    <limit lower=\"" + fmt(actuation->limits.min) + "\" upper=\"" + fmt(actuation->limits.max) +
            "\" effort=\"" + fmt(effort) + "\" velocity=\"" + fmt(kVelocityLimit) + "\"/>\n";
  }
  return text + "  </joint>\n";
}

// ---- the links -----------------------------------------------------------------------------------

// Pelvis: mass and COM from Winter, inertia from a box (Winter has no rg for it). The COM is 0.105
// of L4-L5 -> GT below the waist, so above the hip line by (1 - 0.105) waist heights.
double pelvis_com_z(const Proportions& b) { return (1 - value(b.t.pelvis.com)) * b.waist_z; }

std::string pelvis_link(const Proportions& b) {
  const double m = b.mass_of(b.t.pelvis);
  const std::string source =
      "Winter Table 4.1 'pelvis' (L4-L5 / greater trochanter): mass " + b.t.pelvis.mass + " M; COM " + b.t.pelvis.com +
      " of the waist-to-hip-line length below the waist, on the z axis. Frame at the midpoint of the hip joints. "
      "Design choices: waist " +
      fmt(kWaistAboveHip) +
      " H above the hip line (Winter gives no L4-L5 height); "
      "inertia of a solid box " +
      fmt(kPelvisDepth) + " H deep, W wide, " + fmt(kWaistAboveHip) +
      " H tall taken about the COM (Winter gives no radius of gyration for the pelvis); visual: that box.";
  const Triple size{kPelvisDepth * b.H, b.W, b.waist_z};
  return link_xml(
      "pelvis", source,
      inertial_xml(m, {0, 0, pelvis_com_z(b)}, box_inertia(m, size)) + box_xml("visual", {0, 0, size[2] / 2}, size));
}

// Trunk: HAT less the pelvis, its COM placed so that pelvis + trunk have the HAT COM:
// (m_HAT z_HAT - m_pelvis z_pelvis) / m_trunk above the hip line, in the trunk frame less the waist height.
double trunk_com_z(const Proportions& b) {
  const double hat_com_z = value(b.t.hat.com) * b.hat_length;
  const double above_hip = (b.hat_mass() * hat_com_z - b.mass_of(b.t.pelvis) * pelvis_com_z(b)) / b.trunk_mass();
  return above_hip - b.waist_z;
}

std::string trunk_link(const Proportions& b) {
  const double m = b.trunk_mass();
  const double rg = value(b.t.hat.rg);
  const double i_pitch = m * std::pow(rg * b.hat_length, 2);
  const Triple size{kTrunkDepth * b.H, kTrunkWidth * b.H, b.trunk_length};
  const WinterSegment& hat = b.t.hat;
  const std::string source =
      "Winter Table 4.1 'HAT (head arms trunk)' less 'pelvis': mass (" + hat.mass + " - " + b.t.pelvis.mass +
      ") M (BopBop has no arms or head; their mass is lumped in the trunk so that the body totals M). Frame at "
      "the waist joints; the trunk runs to the glenohumeral height, " +
      hat.length + " H above the hip line (Fig. 4.1). COM placed so that pelvis + trunk have the HAT COM, " + hat.com +
      " of that length above the hip line. Ixx = Iyy = m (" + hat.rg +
      " L_HAT)^2, the HAT radius of gyration (approximation: the pelvis's share of it is ignored); Izz from a "
      "solid box " +
      fmt(kTrunkDepth) + " H x " + fmt(kTrunkWidth) + " H x trunk length (design choice); visual: that box.";
  return link_xml("trunk", source,
                  inertial_xml(m, {0, 0, trunk_com_z(b)}, {i_pitch, i_pitch, box_inertia(m, size)[2]}) +
                      box_xml("visual", {0, 0, size[2] / 2}, size));
}

// Leg segments: Winter's mass, COM and rg; the long-axis inertia from a box.
std::string long_segment_link(const Proportions& b, const std::string& name, const WinterSegment& s, double section) {
  const double m = b.mass_of(s), length = b.length_of(s);
  const Triple size{section * b.H, section * b.H, length};
  const double i_transverse = m * std::pow(value(s.rg) * length, 2);
  const std::string source = "Winter Table 4.1 '" + s.name + "' (" + s.endpoints + "): mass " + s.mass + " M, COM " +
                             s.com + " L below the proximal joint, Ixx = Iyy = m (" + s.rg + " L)^2; L = " + s.length +
                             " H (Fig. 4.1). Izz from a solid box " + fmt(section) + " H x " + fmt(section) +
                             " H x L (design choice); visual: that box.";
  return link_xml(
      name, source,
      inertial_xml(m, {0, 0, -value(s.com) * length}, {i_transverse, i_transverse, box_inertia(m, size)[2]}) +
          box_xml("visual", {0, 0, -length / 2}, size));
}

std::string foot_link(const Proportions& b, const std::string& name) {
  const WinterSegment& foot = b.t.foot;
  const double m = b.mass_of(foot);
  const double i_pitch = m * std::pow(value(foot.rg) * kMalleolusToMt2 * b.foot_length, 2);
  const Triple envelope = box_inertia(m, {b.foot_length, b.foot_breadth, b.ankle_height});
  const std::string source =
      "Winter Table 4.1 'foot' (lateral malleolus / head of metatarsal II): mass " + foot.mass +
      " M; Fig. 4.1: length " + foot.length + " H, breadth " + fmt(b.t.foot_breadth) + " H, ankle height " +
      fmt(b.t.ankle_height) + " H. Frame at the ankle joint. Design choices: the ankle is " + fmt(kAnkleFromHeel) +
      " foot lengths ahead of the heel; Winter's COM is halfway between malleolus and MT II head; it is taken at "
      "the sole centre, x = " +
      fmt(kAnkleFromHeel) +
      " foot lengths, z = -0.5 ankle height (approximation: halfway along the malleolus to MT II line would be "
      "x = " +
      fmt(0.5 * kMalleolusToMt2) + " foot lengths); Iyy = m (" + foot.rg +
      " l)^2 with the malleolus to MT II length l taken as " + fmt(kMalleolusToMt2) +
      " foot lengths; Ixx, Izz from a solid box foot length x breadth x ankle height. Collision (the sole) and "
      "visual: a box foot length x breadth x " +
      fmt(kSoleThickness) + " ankle height whose bottom face is the sole.";
  // The sole box: its bottom face is the sole, ankle height below the ankle.
  const double thickness = kSoleThickness * b.ankle_height;
  const Triple centre{b.sole_x, 0, -b.ankle_height + thickness / 2};
  const Triple size{b.foot_length, b.foot_breadth, thickness};
  return link_xml(name, source,
                  inertial_xml(m, {b.sole_x, 0, -0.5 * b.ankle_height}, {envelope[0], i_pitch, envelope[2]}) +
                      box_xml("visual", centre, size) + box_xml("collision", centre, size));
}

// One leg: right at y = -W/2, left at y = +W/2.
std::string leg_xml(const Proportions& b, const std::string& side, double lateral) {
  const double thigh = b.length_of(b.t.thigh), shank = b.length_of(b.t.shank);
  return joint_xml(side + "_hip_pitch", "revolute", "pelvis", side + "_thigh", {0, lateral * b.W / 2, 0},
                   Actuation{kPitch, kHipLimits, b.M}) +
         long_segment_link(b, side + "_thigh", b.t.thigh, kThighSection) +
         joint_xml(side + "_knee_pitch", "revolute", side + "_thigh", side + "_shank", {0, 0, -thigh},
                   Actuation{kPitch, kKneeLimits, b.M}) +
         long_segment_link(b, side + "_shank", b.t.shank, kShankSection) +
         joint_xml(side + "_ankle_pitch", "revolute", side + "_shank", side + "_foot", {0, 0, -shank},
                   Actuation{kPitch, kAnkleLimits, b.M}) +
         foot_link(b, side + "_foot");
}

std::string upper_body_xml(const Proportions& b) {
  return pelvis_link(b) +
         joint_xml("waist_pitch", "revolute", "pelvis", "waist", {0, 0, b.waist_z},
                   Actuation{kPitch, kWaistLimits, b.M}) +
         link_xml("waist", "massless link between the two waist joints (no <inertial>; urdfdom accepts that)") +
         joint_xml("waist_roll", "revolute", "waist", "trunk", {0, 0, 0}, Actuation{kRoll, kWaistLimits, b.M}) +
         trunk_link(b) + joint_xml("pen_joint", "fixed", "trunk", "pen", {0, 0, b.trunk_length}) +
         link_xml("pen",
                  "massless frame at the top of the trunk (glenohumeral height) on its axis: the paper's pen at the "
                  "top of the trunk");
}

// ---- the header ----------------------------------------------------------------------------------

// "bopbop-body: height=1 m mass=30 kg hip_width=0.1 H", and the fields set instead of Winter's.
std::string body_line(const Proportions& b) {
  std::string line =
      "bopbop-body: height=" + fmt(b.H) + " m mass=" + fmt(b.M) + " kg hip_width=" + fmt(b.W / b.H) + " H";
  if (b.p.foot_length) line += " foot_length=" + fmt(*b.p.foot_length) + " m";
  if (b.p.foot_width) line += " foot_width=" + fmt(*b.p.foot_width) + " m";
  if (b.p.trunk_mass_share) line += " trunk_mass_share=" + fmt(*b.p.trunk_mass_share);
  return line;
}

// What the header says of each parameter set instead of Winter's proportions (none for the reference).
std::vector<std::string> set_instead(const Proportions& b) {
  std::vector<std::string> lines;
  const auto instead = [&](const std::string& what, const std::string& winter) {
    lines.push_back("  " + what + " (Winter: " + winter + ");");
  };
  if (b.p.foot_length) instead("foot length " + fmt(b.foot_length) + " m", b.t.foot.length + " H");
  if (b.p.foot_width) instead("foot breadth " + fmt(b.foot_breadth) + " m", fmt(b.t.foot_breadth) + " H");
  if (b.p.trunk_mass_share)
    instead("trunk mass " + fmt(*b.p.trunk_mass_share) + " M, every other link's mass " + fmt(b.leg_scale) +
                " times Winter's so that the links total M",
            b.t.hat.mass + " - " + b.t.pelvis.mass + " M");
  if (lines.empty()) return lines;
  lines.insert(lines.begin(), {"", "Set instead of Winter's proportions (the comments below give Winter's):"});
  return lines;
}

std::string header(const Proportions& b) {
  const Anthropometry& t = b.t;
  const std::string H = fmt(b.H), M = fmt(b.M), W = fmt(b.W / b.H);
  std::vector<std::string> lines = {
      "BopBop: the eight-joint biped of Pires and Lima's simulator (Vukobratovic's semi-inverse",
      "method): two legs with ankle, knee and hip pitch joints, a waist with a pitch and a roll",
      "joint, a trunk, no arms or head.",
      "",
      body_line(b),
      "",
      "Scaled to a body of height H = " + H + " m and mass M = " + M +
          " kg (total of the links: " + fmt(b.total_mass()) + " kg);",
      "hip joint spacing W = " + W + " H = " + fmt(b.W) + " m."};
  for (const std::string& line : set_instead(b)) lines.push_back(line);
  const std::vector<std::string> rest = {
      "",
      "Generated by BopBop's engine (engine/body.cpp) from the parameters on the bopbop-body line;",
      "`bopbop body` writes it. Given no body, it writes the reference body, models/bopbop.urdf:",
      "a test checks that the committed file equals its output byte for byte. Do not edit this",
      "file by hand.",
      "",
      "Sources. Every mass fraction, centre-of-mass fraction and radius of gyration is Winter (2009),",
      "Biomechanics and Motor Control of Human Movement, Table 4.1 (Dempster 1955 via Miller and",
      "Nelson 1976 / Plagenhoef 1971); every length as a fraction of H is Winter Fig. 4.1 (after",
      "Drillis and Contini 1966): thigh " + fmt(value(t.thigh.length)) + " H, shank " + fmt(value(t.shank.length)) +
          " H, foot length " + fmt(value(t.foot.length)) + " H, foot breadth " + fmt(t.foot_breadth) + " H,",
      "ankle height " + fmt(t.ankle_height) + " H, greater trochanter to glenohumeral joint " +
          fmt(value(t.hat.length)) + " H. The engine reads them from",
      "models/anthropometry/anthropometry.csv; its provenance and licences are in",
      "models/anthropometry/anthropometry_SOURCE.txt, the verbatim source tables in",
      "models/anthropometry/anthropometry_sources/. Each link below says where its numbers come from.",
      "",
      "Frames: x forward, y left, z up, SI units, radians. At zero joint angles BopBop stands with",
      "its legs straight down and its feet flat; no joint origin is rotated, so every link frame is",
      "then parallel to the pelvis frame. The pelvis frame is at the midpoint of the hip joints",
      "(the hip line, at greater-trochanter height, thigh + shank + ankle height above the sole).",
      "",
      "Sign conventions (child frame = parent frame * origin * R(axis, q); a positive rotation",
      "about +y takes +z towards +x, a positive rotation about +x takes +y towards +z):",
      "  hip_pitch > 0: the thigh swings back (hip extension);",
      "  knee_pitch > 0: the shank swings back (knee flexion); limits 0 to 2.3, no hyperextension;",
      "  ankle_pitch > 0: toes down (plantarflexion);",
      "  waist_pitch > 0: the trunk leans forward;",
      "  waist_roll > 0 (axis +x): the top of the trunk moves towards -y, the trunk leans to its right.",
      "",
      "Design choices (Winter gives none of these):",
      "  waist joints (pitch, then roll, at one point) " + fmt(kWaistAboveHip) + " H above the hip line:",
      "    Winter gives no L4-L5 height;",
      "  pelvis inertia from a solid box " + fmt(kPelvisDepth) + " H deep, W wide, " + fmt(kWaistAboveHip) +
          " H tall: Winter gives no radius",
      "    of gyration for the pelvis;",
      "  trunk = head, arms and trunk (HAT) less the pelvis: BopBop has no arms or head, their mass",
      "    is lumped in the trunk so that the links total M; its COM puts the pelvis + trunk COM at",
      "    Winter's HAT COM; its pitch and roll inertias use the HAT radius of gyration, ignoring",
      "    the pelvis's share; its yaw inertia is that of a box " + fmt(kTrunkDepth) + " H x " + fmt(kTrunkWidth) +
          " H x its length;",
      "  long-axis (z) inertias of thigh and shank, not in Winter, from boxes of square section",
      "    " + fmt(kThighSection) + " H and " + fmt(kShankSection) + " H;",
      "  foot: ankle " + fmt(kAnkleFromHeel) + " foot lengths ahead of the heel; COM at x = " + fmt(kAnkleFromHeel) +
          " foot lengths, z = -0.5 ankle height;",
      "    malleolus to MT II head taken as " + fmt(kMalleolusToMt2) +
          " foot lengths; the sole is the foot's collision box,",
      "    " + fmt(kSoleThickness) + " ankle height thick, its bottom face ankle height below the ankle;",
      "  the waist link and the pen link are massless: they have no <inertial> (urdfdom accepts that);",
      "  pen: a fixed frame at the top of the trunk (glenohumeral height) on its axis, the paper's",
      "    pen at the top of the trunk;",
      "  effort and velocity limits are nominal: " + fmt(kEffortAt30Kg) + " N m at 30 kg, scaled with M, and " +
          fmt(kVelocityLimit) + " rad/s."};
  lines.insert(lines.end(), rest.begin(), rest.end());
  std::string text;
  for (std::size_t i = 0; i < lines.size(); ++i) text += (i ? "\n" : "") + (lines[i].empty() ? "" : "  " + lines[i]);
  if (text.find("--") != std::string::npos) throw std::logic_error("the URDF header holds \"--\"");
  return "<?xml version=\"1.0\"?>\n<!--\n" + text + "\n-->\n";
}

// "hip_width must be between 0.064 and 0.48 m (0.04 to 0.3 of the height 1.6 m), got 0.6".
void check_share_of_height(const std::string& field, const std::optional<double>& value, const Range& share,
                           double height) {
  if (!value) return;
  const Range metres{share.min * height, share.max * height};
  if (std::isfinite(*value) && metres.contains(*value)) return;
  std::ostringstream out;
  out << field << " must be " << range_text(metres, "m") << " (" << share.min << " to " << share.max
      << " of the height " << height << " m), got " << *value;
  throw ParameterError(field, out.str());
}

// The feet sit under the hips (LegMotion): side by side, feet wider than the hip spacing overlap.
void check_feet_apart(const Proportions& b) {
  if (b.foot_breadth < b.W) return;
  std::ostringstream out;
  out << "foot_width (" << b.foot_breadth << " m) must be less than hip_width (" << b.W
      << " m): the feet stand under the hips and would overlap";
  throw ParameterError(b.p.foot_width ? "foot_width" : "hip_width", out.str());
}

}  // namespace

Anthropometry load_anthropometry(const std::string& csv_path) {
  const std::map<std::string, Row> rows = read_rows(csv_path);
  Anthropometry table;
  table.source = csv_path;
  table.foot = segment(csv_path, rows, "foot", true);
  table.shank = segment(csv_path, rows, "leg (shank)", true);
  table.thigh = segment(csv_path, rows, "thigh", true);
  table.pelvis = segment(csv_path, rows, "pelvis", false);
  table.hat = segment(csv_path, rows, "HAT (head arms trunk)", true);
  table.ankle_height = note_fraction(csv_path, table.foot, "ankle height");
  table.foot_breadth = note_fraction(csv_path, table.foot, "foot breadth");
  return table;
}

void validate(const BodyParameters& body) {
  check_range("height", body.height, BodyParameters::kHeight, "m");
  check_range("mass", body.mass, BodyParameters::kMass, "kg");
  check_share_of_height("hip_width", body.hip_width, BodyParameters::kHipWidth, body.height);
  check_share_of_height("foot_length", body.foot_length, BodyParameters::kFootLength, body.height);
  check_share_of_height("foot_width", body.foot_width, BodyParameters::kFootWidth, body.height);
  if (body.trunk_mass_share)
    check_range("trunk_mass_share", *body.trunk_mass_share, BodyParameters::kTrunkMassShare, "");
}

std::string body_urdf(const BodyParameters& body, const Anthropometry& table) {
  validate(body);
  const Proportions b(body, table);
  check_feet_apart(b);
  return header(b) + "<robot name=\"bopbop\">\n" + upper_body_xml(b) + leg_xml(b, "right", -1) +
         leg_xml(b, "left", +1) + "</robot>\n";
}

}  // namespace bopbop
