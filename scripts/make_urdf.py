#!/usr/bin/env python3
"""Write BopBop's URDF (models/bopbop.urdf) from Winter's anthropometric table.

Masses, centres of mass and radii of gyration are Winter (2009) Table 4.1, segment lengths
Winter Fig. 4.1, both read from models/anthropometry/anthropometry.csv and scaled to a body of
height H and mass M. Everything Winter does not give is a design choice, named as such below
and in the file's header. Python 3 standard library only.

    python3 scripts/make_urdf.py [--height H] [--mass M] [--hip-width W_FRACTION] [--out FILE]

With no options it rewrites the committed models/bopbop.urdf, byte for byte (a test checks).
"""
import argparse
import csv
import math
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CSV_PATH = ROOT / "models" / "anthropometry" / "anthropometry.csv"
DEFAULT_OUT = ROOT / "models" / "bopbop.urdf"
DEFAULT_HEIGHT = 1.0  # m
DEFAULT_MASS = 30.0  # kg
DEFAULT_HIP_WIDTH = 0.10  # fraction of H

# Design choices, as fractions of H unless stated (Winter gives none of these).
WAIST_ABOVE_HIP = 0.05  # waist joints above the hip line: Winter gives no L4-L5 height
PELVIS_DEPTH = 0.10  # pelvis box along x
TRUNK_DEPTH, TRUNK_WIDTH = 0.12, 0.18  # trunk box section (x, y)
THIGH_SECTION, SHANK_SECTION = 0.06, 0.05  # square section of the leg boxes
ANKLE_FROM_HEEL = 0.25  # foot lengths from the heel to the ankle
MALLEOLUS_TO_MT2 = 0.75  # foot lengths: Winter's inertial foot segment, malleolus to MT II head
SOLE_THICKNESS = 0.5  # ankle heights: thickness of the sole (collision and visual) box
EFFORT_AT_30_KG = 30.0  # N m, scaled with M: nominal
VELOCITY_LIMIT = 10.0  # rad/s: nominal
LIMITS = {  # rad
    "waist_pitch": (-0.9, 0.9), "waist_roll": (-0.9, 0.9),
    "hip_pitch": (-1.2, 1.2), "knee_pitch": (0.0, 2.3), "ankle_pitch": (-0.8, 0.8),
}
PITCH, ROLL = (0.0, 1.0, 0.0), (1.0, 0.0, 0.0)

# Rows of the CSV that BopBop uses.
FOOT, SHANK, THIGH, PELVIS, HAT = "foot", "leg (shank)", "thigh", "pelvis", "HAT (head arms trunk)"


def read_table(path):
    """Winter's rows by segment name, '#' comment lines skipped."""
    with open(path, newline="") as f:
        lines = [line for line in f if not line.startswith("#")]
    return {row["segment"]: row for row in csv.DictReader(lines)}


def number(row, column):
    return float(row[column])


def note_fraction(row, label):
    """A fraction of H stated in a row's notes as 'label = 0.039H' (Fig. 4.1 values)."""
    match = re.search(re.escape(label) + r"\s*=\s*([0-9.]+)H", row["length_definition_and_notes"])
    if not match:
        raise SystemExit(f"{CSV_PATH}: row '{row['segment']}' does not state '{label} = ...H'")
    return float(match.group(1))


def fmt(x):
    """12 significant digits: exact for the table's fractions, free of float noise, stable."""
    if abs(x) < 1e-15:
        x = 0.0
    return "%.12g" % x


def vec(v):
    return " ".join(fmt(x) for x in v)


def comment(text, indent=""):
    # An XML comment may not contain "--".
    assert "--" not in text, text
    return f"{indent}<!-- {text} -->\n"


def box_inertia(m, size):
    """Solid box about its centre: Ixx = m (y^2 + z^2) / 12, and cyclically."""
    x, y, z = size
    return (m * (y * y + z * z) / 12, m * (x * x + z * z) / 12, m * (x * x + y * y) / 12)


def inertial_xml(mass, com, diagonal):
    ixx, iyy, izz = diagonal
    return (
        "    <inertial>\n"
        f'      <origin xyz="{vec(com)}" rpy="0 0 0"/>\n'
        f'      <mass value="{fmt(mass)}"/>\n'
        f'      <inertia ixx="{fmt(ixx)}" ixy="0" ixz="0" iyy="{fmt(iyy)}" iyz="0" izz="{fmt(izz)}"/>\n'
        "    </inertial>\n"
    )


def box_xml(tag, centre, size):
    return (
        f"    <{tag}>\n"
        f'      <origin xyz="{vec(centre)}" rpy="0 0 0"/>\n'
        f'      <geometry><box size="{vec(size)}"/></geometry>\n'
        f"    </{tag}>\n"
    )


def link_xml(name, source, inertial="", boxes=""):
    body = inertial + boxes
    element = f'  <link name="{name}">\n{body}  </link>\n' if body else f'  <link name="{name}"/>\n'
    return comment(f"{name}: {source}", "  ") + element


def joint_xml(name, kind, parent, child, origin, axis=None, limits=None, mass=0.0):
    text = f'  <joint name="{name}" type="{kind}">\n'
    text += f'    <parent link="{parent}"/>\n    <child link="{child}"/>\n'
    text += f'    <origin xyz="{vec(origin)}" rpy="0 0 0"/>\n'
    if axis is not None:
        effort = EFFORT_AT_30_KG * mass / 30.0
        text += f'    <axis xyz="{vec(axis)}"/>\n'
        text += (f'    <limit lower="{fmt(limits[0])}" upper="{fmt(limits[1])}" '
                 f'effort="{fmt(effort)}" velocity="{fmt(VELOCITY_LIMIT)}"/>\n')
    return text + "  </joint>\n"


class Body:
    """BopBop's segments scaled to height H (m), mass M (kg) and hip spacing W = hip_width H."""

    def __init__(self, table, height, mass, hip_width):
        self.t, self.H, self.M, self.W_fraction = table, height, mass, hip_width
        self.W = hip_width * height
        self.waist_z = WAIST_ABOVE_HIP * height
        self.hat_length = number(table[HAT], "segment_length_fraction_of_height") * height
        self.trunk_length = self.hat_length - self.waist_z  # waist to glenohumeral height
        foot = table[FOOT]
        self.foot_length = number(foot, "segment_length_fraction_of_height") * height
        self.ankle_height = note_fraction(foot, "ankle height") * height
        self.foot_breadth = note_fraction(foot, "foot breadth") * height
        self.sole_x = ANKLE_FROM_HEEL * self.foot_length  # sole centre ahead of the ankle

    def fraction(self, segment, column):
        return number(self.t[segment], column)

    def text(self, segment, column):
        """A table entry as the CSV writes it, for the comments."""
        return self.t[segment][column]

    def mass_of(self, segment):
        return self.fraction(segment, "mass_fraction_of_body_mass") * self.M

    def length_of(self, segment):
        return self.fraction(segment, "segment_length_fraction_of_height") * self.H

    # Pelvis: mass and COM from Winter, inertia from a box (Winter has no rg for it).
    def pelvis_com_z(self):
        """Above the hip line: Winter's COM is 0.105 of L4-L5 -> GT from L4-L5 (the waist)."""
        return (1 - self.fraction(PELVIS, "com_from_proximal_fraction_of_length")) * self.waist_z

    def pelvis_box(self):
        return (PELVIS_DEPTH * self.H, self.W, self.waist_z)

    def pelvis_link(self):
        m = self.mass_of(PELVIS)
        source = (f"Winter Table 4.1 'pelvis' (L4-L5 / greater trochanter): mass "
                  f"{self.text(PELVIS, 'mass_fraction_of_body_mass')} M; COM "
                  f"{self.text(PELVIS, 'com_from_proximal_fraction_of_length')} of the "
                  f"waist-to-hip-line length below the waist, on the z axis. Frame at the midpoint "
                  f"of the hip joints. Design choices: waist {WAIST_ABOVE_HIP} H above the hip "
                  f"line (Winter gives no L4-L5 height); inertia of a solid box {PELVIS_DEPTH} H "
                  f"deep, W wide, {WAIST_ABOVE_HIP} H tall taken about the COM (Winter gives no "
                  f"radius of gyration for the pelvis); visual: that box.")
        size = self.pelvis_box()
        inertial = inertial_xml(m, (0, 0, self.pelvis_com_z()), box_inertia(m, size))
        return link_xml("pelvis", source, inertial, box_xml("visual", (0, 0, size[2] / 2), size))

    # Trunk: HAT less the pelvis, placed so that pelvis + trunk have the HAT COM.
    def trunk_mass(self):
        return self.mass_of(HAT) - self.mass_of(PELVIS)

    def trunk_com_z(self):
        """In the trunk frame: (m_HAT z_HAT - m_pelvis z_pelvis) / m_trunk, less the waist height."""
        hat_com_z = self.fraction(HAT, "com_from_proximal_fraction_of_length") * self.hat_length
        above_hip = (self.mass_of(HAT) * hat_com_z
                     - self.mass_of(PELVIS) * self.pelvis_com_z()) / self.trunk_mass()
        return above_hip - self.waist_z

    def trunk_box(self):
        return (TRUNK_DEPTH * self.H, TRUNK_WIDTH * self.H, self.trunk_length)

    def trunk_link(self):
        m = self.trunk_mass()
        rg = self.fraction(HAT, "rg_about_com_fraction_of_length")
        i_pitch = m * (rg * self.hat_length) ** 2
        size = self.trunk_box()
        source = (f"Winter Table 4.1 'HAT (head arms trunk)' less 'pelvis': mass "
                  f"({self.text(HAT, 'mass_fraction_of_body_mass')} - "
                  f"{self.text(PELVIS, 'mass_fraction_of_body_mass')}) M (BopBop has no arms "
                  f"or head; their mass is lumped in the trunk so that the body totals M). Frame at "
                  f"the waist joints; the trunk runs to the glenohumeral height, "
                  f"{self.text(HAT, 'segment_length_fraction_of_height')} H above the hip line "
                  f"(Fig. 4.1). COM placed so that pelvis + trunk have the HAT COM, "
                  f"{self.text(HAT, 'com_from_proximal_fraction_of_length')} of that length "
                  f"above the hip line. Ixx = Iyy = m "
                  f"({self.text(HAT, 'rg_about_com_fraction_of_length')} L_HAT)^2, the HAT radius of gyration "
                  f"(approximation: the pelvis's share of it is ignored); Izz from a solid box "
                  f"{TRUNK_DEPTH} H x {TRUNK_WIDTH} H x trunk length (design choice); visual: that box.")
        inertial = inertial_xml(m, (0, 0, self.trunk_com_z()), (i_pitch, i_pitch, box_inertia(m, size)[2]))
        return link_xml("trunk", source, inertial, box_xml("visual", (0, 0, size[2] / 2), size))

    # Leg segments: Winter's mass, COM and rg; the long-axis inertia from a box.
    def long_segment_link(self, name, segment, section):
        m, length = self.mass_of(segment), self.length_of(segment)
        com = self.fraction(segment, "com_from_proximal_fraction_of_length")
        rg = self.fraction(segment, "rg_about_com_fraction_of_length")
        size = (section * self.H, section * self.H, length)
        i_transverse = m * (rg * length) ** 2
        source = (f"Winter Table 4.1 '{segment}' ({self.t[segment]['endpoints_proximal/distal']}): "
                  f"mass {self.text(segment, 'mass_fraction_of_body_mass')} M, COM "
                  f"{self.text(segment, 'com_from_proximal_fraction_of_length')} L below the "
                  f"proximal joint, Ixx = Iyy = m ({self.text(segment, 'rg_about_com_fraction_of_length')} L)^2; L = "
                  f"{self.text(segment, 'segment_length_fraction_of_height')} H (Fig. 4.1). "
                  f"Izz from a solid box {section} H x {section} H x L (design choice); visual: that box.")
        inertial = inertial_xml(m, (0, 0, -com * length),
                                (i_transverse, i_transverse, box_inertia(m, size)[2]))
        return link_xml(name, source, inertial, box_xml("visual", (0, 0, -length / 2), size))

    def sole_box(self):
        """Centre and size of the sole box: its bottom face is the sole, ankle height below the ankle."""
        thickness = SOLE_THICKNESS * self.ankle_height
        centre = (self.sole_x, 0, -self.ankle_height + thickness / 2)
        return centre, (self.foot_length, self.foot_breadth, thickness)

    def foot_link(self, name):
        m = self.mass_of(FOOT)
        rg = self.fraction(FOOT, "rg_about_com_fraction_of_length")
        i_pitch = m * (rg * MALLEOLUS_TO_MT2 * self.foot_length) ** 2
        envelope = box_inertia(m, (self.foot_length, self.foot_breadth, self.ankle_height))
        com = (self.sole_x, 0, -0.5 * self.ankle_height)
        source = (f"Winter Table 4.1 'foot' (lateral malleolus / head of metatarsal II): mass "
                  f"{self.text(FOOT, 'mass_fraction_of_body_mass')} M; Fig. 4.1: length "
                  f"{self.text(FOOT, 'segment_length_fraction_of_height')} H, breadth "
                  f"{note_fraction(self.t[FOOT], 'foot breadth')} H, ankle height "
                  f"{note_fraction(self.t[FOOT], 'ankle height')} H. Frame at the ankle joint. "
                  f"Design choices: the ankle is {ANKLE_FROM_HEEL} foot lengths ahead of the heel; "
                  f"Winter's COM is halfway between malleolus and MT II head; it is taken at the sole "
                  f"centre, x = {ANKLE_FROM_HEEL} foot lengths, z = -0.5 ankle height (approximation: "
                  f"halfway along the malleolus to MT II line would be x = "
                  f"{fmt(0.5 * MALLEOLUS_TO_MT2)} foot lengths); Iyy = "
                  f"m ({self.text(FOOT, 'rg_about_com_fraction_of_length')} l)^2 with the malleolus to MT II "
                  f"length l taken as {MALLEOLUS_TO_MT2} "
                  f"foot lengths; Ixx, Izz from a solid box foot length x breadth x ankle height. "
                  f"Collision (the sole) and visual: a box foot length x breadth x "
                  f"{SOLE_THICKNESS} ankle height whose bottom face is the sole.")
        inertial = inertial_xml(m, com, (envelope[0], i_pitch, envelope[2]))
        centre, size = self.sole_box()
        return link_xml(name, source, inertial,
                        box_xml("visual", centre, size) + box_xml("collision", centre, size))

    def leg_xml(self, side, lateral):
        """One leg: right at y = -W/2, left at y = +W/2."""
        thigh, shank = self.length_of(THIGH), self.length_of(SHANK)
        m = self.M
        return (
            joint_xml(f"{side}_hip_pitch", "revolute", "pelvis", f"{side}_thigh",
                      (0, lateral * self.W / 2, 0), PITCH, LIMITS["hip_pitch"], m)
            + self.long_segment_link(f"{side}_thigh", THIGH, THIGH_SECTION)
            + joint_xml(f"{side}_knee_pitch", "revolute", f"{side}_thigh", f"{side}_shank",
                        (0, 0, -thigh), PITCH, LIMITS["knee_pitch"], m)
            + self.long_segment_link(f"{side}_shank", SHANK, SHANK_SECTION)
            + joint_xml(f"{side}_ankle_pitch", "revolute", f"{side}_shank", f"{side}_foot",
                        (0, 0, -shank), PITCH, LIMITS["ankle_pitch"], m)
            + self.foot_link(f"{side}_foot")
        )

    def upper_body_xml(self):
        m = self.M
        return (
            self.pelvis_link()
            + joint_xml("waist_pitch", "revolute", "pelvis", "waist", (0, 0, self.waist_z),
                        PITCH, LIMITS["waist_pitch"], m)
            + link_xml("waist", "massless link between the two waist joints (no <inertial>; "
                       "urdfdom accepts that)")
            + joint_xml("waist_roll", "revolute", "waist", "trunk", (0, 0, 0),
                        ROLL, LIMITS["waist_roll"], m)
            + self.trunk_link()
            + joint_xml("pen_joint", "fixed", "trunk", "pen", (0, 0, self.trunk_length))
            + link_xml("pen", "massless frame at the top of the trunk (glenohumeral height) on "
                       "its axis: the paper's pen at the top of the trunk")
        )

    def robot_xml(self):
        return ('<robot name="bopbop">\n' + self.upper_body_xml()
                + self.leg_xml("right", -1) + self.leg_xml("left", +1) + "</robot>\n")

    def total_mass(self):
        return self.mass_of(HAT) + 2 * (self.mass_of(THIGH) + self.mass_of(SHANK) + self.mass_of(FOOT))


def header(body):
    H, M, W = fmt(body.H), fmt(body.M), fmt(body.W_fraction)
    t = body.t

    def frac(segment, column):
        return fmt(number(t[segment], column))

    lines = [
        "BopBop: the eight-joint biped of Pires and Lima's simulator (Vukobratovic's semi-inverse",
        "method): two legs with ankle, knee and hip pitch joints, a waist with a pitch and a roll",
        "joint, a trunk, no arms or head.",
        "",
        f"bopbop-body: height={H} m mass={M} kg hip_width={W} H",
        "",
        f"Scaled to a body of height H = {H} m and mass M = {M} kg (total of the links: "
        f"{fmt(body.total_mass())} kg);",
        f"hip joint spacing W = {W} H = {fmt(body.W)} m.",
        "",
        f"Generated by scripts/make_urdf.py (python3, standard library) with height {H}, mass {M},",
        f"hip-width {W}: the options of those names, each written with two leading hyphens (an XML",
        "comment cannot hold two hyphens in a row). Running the script with no options from the",
        "repository root rewrites models/bopbop.urdf from the shipped defaults; a test checks that",
        "the committed file equals its output byte for byte. Do not edit this file by hand.",
        "",
        "Sources. Every mass fraction, centre-of-mass fraction and radius of gyration is Winter (2009),",
        "Biomechanics and Motor Control of Human Movement, Table 4.1 (Dempster 1955 via Miller and",
        "Nelson 1976 / Plagenhoef 1971); every length as a fraction of H is Winter Fig. 4.1 (after",
        "Drillis and Contini 1966): thigh " + frac(THIGH, "segment_length_fraction_of_height")
        + " H, shank " + frac(SHANK, "segment_length_fraction_of_height") + " H, foot length "
        + frac(FOOT, "segment_length_fraction_of_height") + " H, foot breadth "
        + fmt(note_fraction(t[FOOT], "foot breadth")) + " H,",
        "ankle height " + fmt(note_fraction(t[FOOT], "ankle height"))
        + " H, greater trochanter to glenohumeral joint "
        + frac(HAT, "segment_length_fraction_of_height") + " H. The script reads them from",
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
        f"  waist joints (pitch, then roll, at one point) {fmt(WAIST_ABOVE_HIP)} H above the hip line:",
        "    Winter gives no L4-L5 height;",
        f"  pelvis inertia from a solid box {fmt(PELVIS_DEPTH)} H deep, W wide, "
        f"{fmt(WAIST_ABOVE_HIP)} H tall: Winter gives no radius",
        "    of gyration for the pelvis;",
        "  trunk = head, arms and trunk (HAT) less the pelvis: BopBop has no arms or head, their mass",
        "    is lumped in the trunk so that the links total M; its COM puts the pelvis + trunk COM at",
        "    Winter's HAT COM; its pitch and roll inertias use the HAT radius of gyration, ignoring",
        f"    the pelvis's share; its yaw inertia is that of a box {fmt(TRUNK_DEPTH)} H x "
        f"{fmt(TRUNK_WIDTH)} H x its length;",
        "  long-axis (z) inertias of thigh and shank, not in Winter, from boxes of square section",
        f"    {fmt(THIGH_SECTION)} H and {fmt(SHANK_SECTION)} H;",
        f"  foot: ankle {fmt(ANKLE_FROM_HEEL)} foot lengths ahead of the heel; COM at x = "
        f"{fmt(ANKLE_FROM_HEEL)} foot lengths, z = -0.5 ankle height;",
        f"    malleolus to MT II head taken as {fmt(MALLEOLUS_TO_MT2)} foot lengths; "
        "the sole is the foot's collision box,",
        f"    {fmt(SOLE_THICKNESS)} ankle height thick, its bottom face ankle height below the ankle;",
        "  the waist link and the pen link are massless: they have no <inertial> (urdfdom accepts that);",
        "  pen: a fixed frame at the top of the trunk (glenohumeral height) on its axis, the paper's",
        "    pen at the top of the trunk;",
        f"  effort and velocity limits are nominal: {fmt(EFFORT_AT_30_KG)} N m at 30 kg, "
        f"scaled with M, and {fmt(VELOCITY_LIMIT)} rad/s.",
    ]
    text = "\n".join(("  " + line) if line else "" for line in lines)
    assert "--" not in text
    return '<?xml version="1.0"?>\n<!--\n' + text + "\n-->\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--height", type=float, default=DEFAULT_HEIGHT, help="body height H (m)")
    parser.add_argument("--mass", type=float, default=DEFAULT_MASS, help="body mass M (kg)")
    parser.add_argument("--hip-width", type=float, default=DEFAULT_HIP_WIDTH,
                        help="hip joint spacing as a fraction of H")
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT, help="URDF file to write")
    args = parser.parse_args()
    for name, value in (("height", args.height), ("mass", args.mass), ("hip-width", args.hip_width)):
        if not (math.isfinite(value) and value > 0):
            parser.error(f"--{name} must be a positive number, not {value}")
    body = Body(read_table(CSV_PATH), args.height, args.mass, args.hip_width)
    args.out.write_text(header(body) + body.robot_xml(), encoding="utf-8")


if __name__ == "__main__":
    main()
