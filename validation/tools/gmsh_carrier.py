"""A whole planet carrier meshed by Gmsh, for the drive-train test that a Gmsh mesh and the
same mesh in Abaqus .inp give the same model.

Gmsh (PyPI package `gmsh`, 4.15.2 when these files were made) builds the carrier of the
built-in li2019 model's first stage with the dimensions of its generated carrier
(crates/drivetrain/data/paper_1p5mw.toml): two annular plates (inner radius 0.18 m,
outer 0.70 m, three pin holes of radius 0.10 m on the sun-planet centre distance
m_n (z_s + z_p) / (2 cos beta) = 12 mm * 75 / (2 cos 20 deg) = 0.478880 m) 0.42 m apart about
z = 0, joined by three radial webs between the pins (as the generator places them). The five
surfaces are fragmented so the plates and webs share their nodes along the joints, then meshed
with 8-node quadrangles. Physical groups: surfaces PLATES and WEBS, curves BORE_A (bore of the
upwind plate, z = -0.21 m), BORE_B (downwind bore) and PIN1..PIN3 (the hole edges of both
plates, hole 1 on +x, counter-clockwise): the names the drive train's carrier interface needs.

Gmsh writes the mesh as MSH 4.1 ASCII (`carrier.msh`) and in its Abaqus export; the export is
edited exactly as in gmsh_reference.py (CPS8 renamed S8, the T3D3 line blocks and the element
sets that listed only them dropped), and the steel shell sections of the generated carrier
(PLATES 0.07 m, WEBS 0.06 m) are appended (`carrier.inp`). The .msh carries no sections: the
test's description gives the same two in `shell_sections`.

Run: pip install gmsh && python3 validation/tools/gmsh_carrier.py
"""
import math
import os

import gmsh

from gmsh_reference import abaqus_as_s8, mesh_and_write

OUT = os.path.join(os.path.dirname(__file__), "..", "..", "crates", "drivetrain", "tests", "data",
                   "gmsh_carrier")
R_IN, R_OUT, R_HOLE, SEP = 0.18, 0.70, 0.10, 0.42
PIN_CIRCLE = 0.012 * (27 + 48) / (2 * math.cos(math.radians(20.0)))
PLANETS = 3


def plate(z):
    occ = gmsh.model.occ
    disk = occ.addDisk(0, 0, z, R_OUT, R_OUT)
    cuts = [occ.addDisk(0, 0, z, R_IN, R_IN)]
    for k in range(PLANETS):
        a = 2 * math.pi * k / PLANETS
        cuts.append(occ.addDisk(PIN_CIRCLE * math.cos(a), PIN_CIRCLE * math.sin(a), z, R_HOLE, R_HOLE))
    out, _ = occ.cut([(2, disk)], [(2, c) for c in cuts])
    return out[0][1]


def web(angle):
    occ = gmsh.model.occ
    # a rectangle in the xz-plane from r = R_IN to R_OUT, z = -SEP/2 to SEP/2, turned to `angle`
    r = occ.addRectangle(R_IN, -SEP / 2, 0, R_OUT - R_IN, SEP)
    occ.rotate([(2, r)], 0, 0, 0, 1, 0, 0, math.pi / 2)
    occ.rotate([(2, r)], 0, 0, 0, 0, 0, 1, angle)
    return r


def build():
    occ = gmsh.model.occ
    za, zb = -SEP / 2, SEP / 2
    pa, pb = plate(za), plate(zb)
    webs = [web(2 * math.pi * (k + 0.5) / PLANETS) for k in range(PLANETS)]
    occ.fragment([(2, pa), (2, pb)], [(2, w) for w in webs])
    occ.synchronize()
    plates, web_surfaces = [], []
    for _, s in gmsh.model.getEntities(2):
        z0, z1 = gmsh.model.getBoundingBox(2, s)[2::3]
        (plates if abs(z1 - z0) < 1e-6 else web_surfaces).append(s)
    gmsh.model.addPhysicalGroup(2, plates, name="PLATES")
    gmsh.model.addPhysicalGroup(2, web_surfaces, name="WEBS")
    groups = {"BORE_A": [], "BORE_B": []}
    groups.update({f"PIN{k + 1}": [] for k in range(PLANETS)})
    pins = [(PIN_CIRCLE * math.cos(2 * math.pi * k / PLANETS),
             PIN_CIRCLE * math.sin(2 * math.pi * k / PLANETS)) for k in range(PLANETS)]
    for _, c in gmsh.model.getEntities(1):
        # classify a curve by three of its points (the webs split the bores into arcs)
        lo, hi = gmsh.model.getParametrizationBounds(1, c)
        pts = [gmsh.model.getValue(1, c, [lo[0] + f * (hi[0] - lo[0])]) for f in (0.1, 0.5, 0.9)]
        if max(abs(p[2] - pts[0][2]) for p in pts) > 1e-6:
            continue  # a web's vertical edge
        if all(abs(math.hypot(p[0], p[1]) - R_IN) < 1e-6 for p in pts):
            groups["BORE_A" if pts[0][2] < 0 else "BORE_B"].append(c)
            continue
        for k, (cx, cy) in enumerate(pins):
            if all(abs(math.hypot(p[0] - cx, p[1] - cy) - R_HOLE) < 1e-6 for p in pts):
                groups[f"PIN{k + 1}"].append(c)
    for name, curves in groups.items():
        assert curves, name
        gmsh.model.addPhysicalGroup(1, curves, name=name)
    return list(groups)


def main():
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.model.add("carrier")
    curve_groups = build()
    raw_inp = "carrier_gmsh.inp"
    version = mesh_and_write(0.09, OUT, "carrier.msh", raw_inp)
    with open(raw_inp) as f:
        text = f.read()
    os.remove(raw_inp)
    text = abaqus_as_s8(text, curve_groups)
    with open("carrier.inp", "w") as f:
        f.write(f"** written by Gmsh {version} (validation/tools/gmsh_carrier.py); CPS8 renamed S8, "
                "T3D3 blocks and their ELSETs dropped\n")
        f.write(text)
        f.write("*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850\n"
                "*SHELL SECTION, ELSET=PLATES, MATERIAL=STEEL\n0.07\n"
                "*SHELL SECTION, ELSET=WEBS, MATERIAL=STEEL\n0.06\n")
    print("wrote", os.path.join(OUT, "carrier.msh"), "and carrier.inp")


if __name__ == "__main__":
    main()
