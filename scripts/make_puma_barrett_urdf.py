#!/usr/bin/env python3
"""Writes model/hands/puma560_barrett.urdf: the Puma 560 arm of [Puma1986]
(standard DH parameters and link inertial parameters, as in Corke's
mdl_puma560) carrying the BarrettHand of model/hands/barrett_bh8.urdf on its
flange. Run from the repository root after changing either source:
    /usr/bin/python3 scripts/make_puma_barrett_urdf.py

Frames. URDF link puma_link<i> has the frame F'_i = F_{i-1} Rz(q_i) (the DH
frame i-1 turned by the joint), so joint i+1 sits at C_i = Tz(d_i) Tx(a_i)
Rx(alpha_i) in it and the DH frame i is F'_i C_i: the link's published centre
of mass r_i (in DH frame i) is at C_i r_i, its principal axes turned by
Rx(alpha_i). The flange (tool frame T = DH frame 6) is puma_flange; the palm
frame H sits at Tz(75 mm) on it (the palm's back face on the flange).
"""
import math
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
# [Puma1986] / mdl_puma560: a (m), d (m), alpha (rad)
DH = [(0, 0, math.pi / 2), (0.4318, 0, 0), (0.0203, 0.15005, -math.pi / 2),
      (0, 0.4318, math.pi / 2), (0, 0, -math.pi / 2), (0, 0, 0)]
# mass (kg), centre of mass r_i in DH frame i (m), principal moments (kg m^2) in DH frame i.
# Link 1: [Puma1986] gives only its moment about the base axis (0.35 kg m^2, the y axis of DH
# frame 1); its mass and other moments do not enter the dynamics (it turns about a fixed axis
# through its centre of mass): 1 kg and Ixx = Izz = 0.175 kg m^2 here (a disc, our choice).
LINKS = [(1.0, (0, 0, 0), (0.175, 0.35, 0.175)),
         (17.4, (-0.3638, 0.006, 0.2275), (0.13, 0.524, 0.539)),
         (4.8, (-0.0203, -0.0141, 0.070), (0.066, 0.086, 0.0125)),
         (0.82, (0, 0.019, 0), (1.8e-3, 1.3e-3, 1.8e-3)),
         (0.34, (0, 0, 0), (0.3e-3, 0.4e-3, 0.3e-3)),
         (0.09, (0, 0, 0.032), (0.15e-3, 0.15e-3, 0.04e-3))]
# joint ranges (deg), Corke's qlim
LIMITS = [(-160, 160), (-110, 110), (-135, 135), (-266, 266), (-100, 100), (-266, 266)]
PALM_ON_FLANGE_M = 0.075
# Drawn geometry of each link (box centre and full size in the link's URDF frame F'_i, m): our
# choice, for `handsim view` only; kind arm uses the hand's boxes alone (occlusion, the table).
BOXES = [((0, 0, -0.12), (0.16, 0.16, 0.24)),           # waist column below the shoulder
         ((0.2159, 0, 0), (0.52, 0.10, 0.12)),          # upper arm, joint 2 to joint 3
         ((0.0102, 0, 0.075), (0.08, 0.08, 0.15)),      # elbow offset d3
         ((0, 0, 0.2159), (0.07, 0.07, 0.40)),          # forearm, joint 4 to the wrist centre
         ((0, 0, 0), (0.06, 0.06, 0.06)),               # wrist
         ((0, 0, 0.01), (0.05, 0.05, 0.02))]            # flange plate


def fmt(x):
    return f"{x:.17g}"


def rx(alpha, v):
    c, s = math.cos(alpha), math.sin(alpha)
    return (v[0], c * v[1] - s * v[2], s * v[1] + c * v[2])


def arm():
    out = ['  <link name="puma_base"/>  <!-- DH frame 0, at the shoulder: welded at hand.base -->']
    parent = "puma_base"
    origin = ("0 0 0", "0 0 0")
    for i, ((a, d, alpha), (m, r, I), (lo, hi), (bc, bs)) in enumerate(zip(DH, LINKS, LIMITS, BOXES), start=1):
        link = f"puma_link{i}"
        out.append(f'  <joint name="puma_j{i}" type="revolute">')
        out.append(f'    <parent link="{parent}"/>\n    <child link="{link}"/>')
        out.append(f'    <origin xyz="{origin[0]}" rpy="{origin[1]}"/>\n    <axis xyz="0 0 1"/>')
        out.append(f'    <limit lower="{fmt(math.radians(lo))}" upper="{fmt(math.radians(hi))}" effort="200" velocity="3"/>')
        out.append('  </joint>')
        com = tuple(x + y for x, y in zip((a, 0, d), rx(alpha, r)))
        out.append(f'  <link name="{link}">  <!-- [Puma1986]: m = {m} kg, r = {r} m, I = {I} kg m^2 (DH frame {i}) -->')
        out.append('    <inertial>')
        out.append(f'      <origin xyz="{" ".join(fmt(x) for x in com)}" rpy="{fmt(alpha)} 0 0"/>')
        out.append(f'      <mass value="{fmt(m)}"/>')
        out.append(f'      <inertia ixx="{fmt(I[0])}" ixy="0" ixz="0" iyy="{fmt(I[1])}" iyz="0" izz="{fmt(I[2])}"/>')
        out.append('    </inertial>')
        out.append(f'    <collision><origin xyz="{" ".join(fmt(x) for x in bc)}" rpy="0 0 0"/>'
                   f'<geometry><box size="{" ".join(fmt(x) for x in bs)}"/></geometry></collision>')
        out.append('  </link>')
        parent = link
        origin = (f"{fmt(a)} 0 {fmt(d)}", f"{fmt(alpha)} 0 0")
    out.append('  <joint name="puma_flange_joint" type="fixed">')
    out.append(f'    <parent link="puma_link6"/>\n    <child link="puma_flange"/>')
    out.append(f'    <origin xyz="{origin[0]}" rpy="{origin[1]}"/>\n  </joint>')
    out.append('  <link name="puma_flange"/>  <!-- tool frame T (DH frame 6) -->')
    out.append('  <joint name="hand_mount" type="fixed">')
    out.append('    <parent link="puma_flange"/>\n    <child link="palm"/>')
    out.append(f'    <origin xyz="0 0 {fmt(PALM_ON_FLANGE_M)}" rpy="0 0 0"/>\n  </joint>')
    return "\n".join(out)


def main():
    hand = (ROOT / "model/hands/barrett_bh8.urdf").read_text()
    body = re.search(r"<robot[^>]*>(.*)</robot>", hand, re.S).group(1)
    text = ('<?xml version="1.0"?>\n'
            '<!-- Generated by scripts/make_puma_barrett_urdf.py: do not edit. The Puma 560 of [Puma1986]\n'
            '     (standard DH parameters and link inertial parameters, as in Corke\'s mdl_puma560; motor\n'
            '     rotor inertias are not modelled) carrying the BarrettHand of barrett_bh8.urdf on its\n'
            '     flange, palm frame at Tz(75 mm) in the tool frame. The analytic twin of the arm is\n'
            '     model/puma560.h (puma560Fk). -->\n'
            '<robot name="puma560_barrett">\n' + arm() + "\n" + body.strip("\n") + "\n</robot>\n")
    (ROOT / "model/hands/puma560_barrett.urdf").write_text(text)


if __name__ == "__main__":
    main()
