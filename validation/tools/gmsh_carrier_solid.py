"""The solid reference of the carrier-torsion case: the generated two-plate carrier with
posts (fe_shell::generators::carrier_with, WebStyle::Posts) built as a solid by Gmsh,
meshed with second-order tetrahedra and written as a CalculiX static deck whose result is
the carrier's torsional stiffness.

Gmsh (PyPI package `gmsh`, 4.15.2 when these files were made) builds, with the dimensions
of the built-in li2019 model's first-stage carrier (crates/drivetrain/data/paper_1p5mw.toml,
plate thickness times the calibrated carrier_thickness_scale 0.7949) and the posts of the
case (validation/cases/fe-shell-carrier-torsion/case.toml, [model]):

* two annular plates, inner radius 0.18 m, outer 0.70 m, thickness 0.07 m x 0.7949 =
  0.055643 m, centred on the shell mid-surfaces z = 0 (plate A) and z = 0.42 m (plate B),
  each with three pin holes of radius 0.10 m on the pin circle
  m_n (z_s + z_p) / (2 cos beta) = 12 mm * 75 / (2 cos 20 deg) = 0.478880 m (hole 1 on +x);
* three posts midway between the holes (at 60, 180 and 300 deg): solid annular sectors of
  the shell post's dimensions, radii 0.38 to 0.58 m (mid radius 0.48 m, radial depth 0.20 m
  = the shell post's thickness), +-12 deg about the bisector, from z = 0 to z = 0.42 m,
  fused with the plates (so their free length between the plates is 0.42 - 0.055643 m).

The fused volume is meshed with 10-node tetrahedra (Mesh.ElementOrder 2, Mesh.MeshSizeMax
= the size given, in m) and written as a CalculiX deck: steel E = 210 GPa, nu = 0.3
(*SOLID SECTION, C3D10); the node set BORE_A (the bore cylinder face of plate A, its full
thickness) clamped in DOFs 1-3; the node set BORE_B (the bore face of plate B) tied to a
rigid body (*RIGID BODY, REF NODE at (0, 0, 0.42), ROT NODE beside it) and a torque
T = 1e6 N m about z on the ROT NODE (*CLOAD, DOF 3); one linear *STATIC step; *NODE PRINT
of U of both nodes (the ROT NODE's U is the rigid body's rotation). The gmsh 10-node
tetrahedron lists its edge nodes as 01 12 20 30 23 31 (0-based corners); CalculiX C3D10
as 12 23 31 14 24 34, so the last two are swapped.

Run (from this folder or anywhere):
  pip install gmsh && python3 validation/tools/gmsh_carrier_solid.py --size 0.03 [--run]
writes validation/cases/fe-shell-carrier-torsion/solid/carrier_h<mm>.inp (`--run`: and runs
`ccx -i carrier_h<mm>` there, parses theta_z of the ROT NODE from the .dat and prints
k = T / theta_z). The case's reference file solid_reference.toml is written from such runs
with --write-reference SIZE1,SIZE2 (both decks are meshed and run; the finer one is the
reference). The decks live in solid/, not ccx/, so that `cargo xtask refgen` (frequency
decks only) leaves them alone. Committed: the 30 mm deck, compressed with `gzip -9 -n`
(`gunzip -k solid/carrier_h30.inp.gz`, then `ccx -i carrier_h30` in solid/ reruns it), and
the .dat results of both meshes; the 20 mm deck (8.6 MB compressed) is remade by
`--size 0.02`. The
shell model it checks is the runner fe-shell/carrier-torsion (crates/validation/src/runners/
carrier_torsion.rs).
"""
import argparse
import math
import os
import re
import subprocess
import time

import gmsh

CASE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "cases",
                    "fe-shell-carrier-torsion")
OUT = os.path.join(CASE, "solid")

SCALE = 0.7949
R_IN, R_OUT, R_HOLE, SEP = 0.18, 0.70, 0.10, 0.42
T_PLATE = 0.07 * SCALE
PIN_CIRCLE = 0.012 * (27 + 48) / (2 * math.cos(math.radians(20.0)))
PLANETS = 3
POST_MID, POST_DEPTH, POST_HALF_ANGLE = 0.48, 0.20, math.radians(12.0)
TORQUE = 1.0e6
E, NU = 2.1e11, 0.3


def plate(zc):
    """Annular plate of thickness T_PLATE centred on z = zc, with the pin holes."""
    occ = gmsh.model.occ
    z0 = zc - T_PLATE / 2
    disk = occ.addCylinder(0, 0, z0, 0, 0, T_PLATE, R_OUT)
    cuts = [occ.addCylinder(0, 0, z0, 0, 0, T_PLATE, R_IN)]
    for k in range(PLANETS):
        a = 2 * math.pi * k / PLANETS
        cuts.append(occ.addCylinder(PIN_CIRCLE * math.cos(a), PIN_CIRCLE * math.sin(a), z0,
                                    0, 0, T_PLATE, R_HOLE))
    out, _ = occ.cut([(3, disk)], [(3, c) for c in cuts])
    return out


def post(phi):
    """Annular-sector post centred on the angle phi (rad), z = 0 .. SEP."""
    occ = gmsh.model.occ
    r1, r2 = POST_MID - POST_DEPTH / 2, POST_MID + POST_DEPTH / 2
    outer = occ.addCylinder(0, 0, 0, 0, 0, SEP, r2, angle=2 * POST_HALF_ANGLE)
    inner = occ.addCylinder(0, 0, 0, 0, 0, SEP, r1, angle=2 * POST_HALF_ANGLE)
    out, _ = occ.cut([(3, outer)], [(3, inner)])
    occ.rotate(out, 0, 0, 0, 0, 0, 1, phi - POST_HALF_ANGLE)
    return out


def build():
    """The fused carrier; physical groups CARRIER (volume), BORE_A and BORE_B (surfaces)."""
    occ = gmsh.model.occ
    parts = plate(0.0) + plate(SEP)
    for k in range(PLANETS):
        parts += post(2 * math.pi * (k + 0.5) / PLANETS)
    fused, _ = occ.fuse(parts[:1], parts[1:])
    occ.synchronize()
    gmsh.model.addPhysicalGroup(3, [t for _, t in fused], name="CARRIER")
    bores = {"BORE_A": [], "BORE_B": []}
    for _, s in gmsh.model.getEntities(2):
        x0, y0, z0, x1, y1, z1 = gmsh.model.getBoundingBox(2, s)
        if abs(x1 - R_IN) < 1e-5 and abs(x0 + R_IN) < 1e-5 and abs(y1 - R_IN) < 1e-5:
            bores["BORE_A" if z1 < SEP / 2 else "BORE_B"].append(s)
    for name, surfaces in bores.items():
        assert surfaces, name
        gmsh.model.addPhysicalGroup(2, surfaces, name=name)


def mesh(size):
    """Mesh with 10-node tetrahedra; return (node ids, coordinates, C3D10 connectivity,
    node sets)."""
    gmsh.option.setNumber("Mesh.ElementOrder", 2)
    gmsh.option.setNumber("Mesh.MeshSizeMax", size)
    gmsh.option.setNumber("Mesh.MeshSizeMin", 0.25 * size)
    gmsh.option.setNumber("Mesh.Optimize", 1)
    gmsh.option.setNumber("Mesh.HighOrderOptimize", 1)
    gmsh.model.mesh.generate(3)
    tags, xyz, _ = gmsh.model.mesh.getNodes()
    coords = {int(t): xyz[3 * i:3 * i + 3] for i, t in enumerate(tags)}
    _, enodes = gmsh.model.mesh.getElementsByType(11)
    conn = []
    for i in range(len(enodes) // 10):
        e = [int(n) for n in enodes[10 * i:10 * i + 10]]
        conn.append(e[:8] + [e[9], e[8]])
    sets = {}
    for dim, tag in gmsh.model.getPhysicalGroups(2):
        name = gmsh.model.getPhysicalName(dim, tag)
        nodes, _ = gmsh.model.mesh.getNodesForPhysicalGroup(dim, tag)
        sets[name] = sorted(int(n) for n in nodes)
    used = sorted({n for e in conn for n in e})
    return used, coords, conn, sets


def write_deck(path, size, version, used, coords, conn, sets):
    """The CalculiX deck (see the module docstring)."""
    ref, rot = max(used) + 1, max(used) + 2
    with open(path, "w") as f:
        f.write(f"** written by validation/tools/gmsh_carrier_solid.py (Gmsh {version}, "
                f"Mesh.MeshSizeMax = {size} m): solid carrier with posts, C3D10,\n"
                f"** {len(conn)} elements, {len(used)} nodes; torsion: BORE_A clamped, "
                f"BORE_B on a rigid body, T = {TORQUE:g} N m about z on the ROT NODE\n")
        f.write("*HEADING\nfe-shell-carrier-torsion solid reference\n*NODE, NSET=NALL\n")
        for n in used:
            x = coords[n]
            f.write(f"{n}, {x[0]:.12e}, {x[1]:.12e}, {x[2]:.12e}\n")
        f.write(f"*NODE, NSET=REFNODES\n{ref}, 0.0, 0.0, {SEP}\n{rot}, 0.0, 0.0, {SEP}\n")
        f.write("*ELEMENT, TYPE=C3D10, ELSET=CARRIER\n")
        for i, e in enumerate(conn):
            f.write(f"{i + 1}, " + ", ".join(map(str, e[:8])) + ",\n"
                    + ", ".join(map(str, e[8:])) + "\n")
        for name in ("BORE_A", "BORE_B"):
            f.write(f"*NSET, NSET={name}\n")
            ids = sets[name]
            for i in range(0, len(ids), 10):
                f.write(", ".join(map(str, ids[i:i + 10])) + "\n")
        f.write(f"*MATERIAL, NAME=STEEL\n*ELASTIC\n{E:.6e}, {NU}\n"
                "*SOLID SECTION, ELSET=CARRIER, MATERIAL=STEEL\n"
                f"*RIGID BODY, NSET=BORE_B, REF NODE={ref}, ROT NODE={rot}\n"
                "*BOUNDARY\nBORE_A, 1, 3\n"
                "*STEP\n*STATIC\n"
                f"*CLOAD\n{rot}, 3, {TORQUE:.6e}\n"
                "*NODE PRINT, NSET=REFNODES\nU\n"
                "*NODE FILE, NSET=REFNODES\nU\n"
                "*END STEP\n")
    return ref, rot


def run_ccx(stem, rot):
    """Run ccx on solid/<stem>.inp; return (theta_z of the ROT NODE (rad), seconds)."""
    t0 = time.time()
    subprocess.run(["ccx", "-i", stem], cwd=OUT, check=True, stdout=subprocess.DEVNULL,
                   env=dict(os.environ, OMP_NUM_THREADS="2"))
    secs = time.time() - t0
    with open(os.path.join(OUT, stem + ".dat")) as f:
        dat = f.read()
    m = re.search(r"^\s*%d\s+(\S+)\s+(\S+)\s+(\S+)\s*$" % rot, dat, re.M)
    if not m:
        raise RuntimeError(f"no displacement of node {rot} in {stem}.dat")
    for ext in ("frd", "sta", "cvg", "12d"):
        try:
            os.remove(os.path.join(OUT, f"{stem}.{ext}"))
        except FileNotFoundError:
            pass
    return float(m.group(3)), secs


def ccx_version():
    out = subprocess.run(["ccx", "-v"], capture_output=True, text=True)
    words = (out.stdout + out.stderr).split()
    return words[words.index("Version") + 1] if "Version" in words else "unknown"


def one(size, run):
    """Build, mesh and write the deck of mesh size `size`; run it when `run`."""
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.model.add("carrier_solid")
    build()
    used, coords, conn, sets = mesh(size)
    version = gmsh.__version__
    gmsh.finalize()
    os.makedirs(OUT, exist_ok=True)
    stem = f"carrier_h{round(size * 1000)}"
    _, rot = write_deck(os.path.join(OUT, stem + ".inp"), size, version, used, coords, conn, sets)
    res = {"size_m": size, "deck": f"solid/{stem}.inp", "n_elements": len(conn),
           "n_nodes": len(used), "gmsh_version": version}
    print(f"{stem}.inp: {len(conn)} C3D10, {len(used)} nodes")
    if run:
        theta, secs = run_ccx(stem, rot)
        res.update(theta_z_rad=theta, k_nm_per_rad=TORQUE / theta, ccx_seconds=secs)
        print(f"{stem}: theta_z = {theta:.6e} rad, k = {TORQUE / theta:.6e} N m/rad, {secs:.1f} s")
    return res


def write_reference(results):
    """solid_reference.toml of the case: the finest run is the reference."""
    results = sorted(results, key=lambda r: -r["size_m"])
    fine = results[-1]
    lines = ["# generated by validation/tools/gmsh_carrier_solid.py --write-reference -- do not edit",
             f'ccx_version = "{ccx_version()}"', f'gmsh_version = "{fine["gmsh_version"]}"',
             f"torque_nm = {TORQUE:.6e}",
             f"# the reference: the finest mesh ({fine['deck']})",
             f"k_nm_per_rad = {fine['k_nm_per_rad']:.6e}", ""]
    for r in results:
        lines += ["[[mesh]]", f'deck = "{r["deck"]}"', f"size_m = {r['size_m']}",
                  f"n_elements = {r['n_elements']}", f"n_nodes = {r['n_nodes']}",
                  f"theta_z_rad = {r['theta_z_rad']:.9e}",
                  f"k_nm_per_rad = {r['k_nm_per_rad']:.6e}",
                  f"ccx_seconds = {r['ccx_seconds']:.1f}", ""]
    with open(os.path.join(CASE, "solid_reference.toml"), "w") as f:
        f.write("\n".join(lines))
    print("wrote", os.path.join(CASE, "solid_reference.toml"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--size", type=float, default=0.03, help="Mesh.MeshSizeMax (m)")
    ap.add_argument("--run", action="store_true", help="run ccx on the deck")
    ap.add_argument("--write-reference", metavar="SIZES",
                    help="comma-separated mesh sizes (m): mesh, run all, write solid_reference.toml")
    a = ap.parse_args()
    if a.write_reference:
        write_reference([one(float(s), True) for s in a.write_reference.split(",")])
    else:
        one(a.size, a.run)


if __name__ == "__main__":
    main()
