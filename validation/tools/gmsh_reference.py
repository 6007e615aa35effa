"""Reference meshes for fe-io's MSH reader, made by Gmsh itself.

Gmsh (PyPI package `gmsh`, 4.15.2 when these files were made) meshes a
carrier-like plate (an annulus with three pin holes) with 8-node quadrangles
and writes the same mesh twice: as MSH 4.1 ASCII and in its Abaqus `.inp`
export. fe-io's test `tests/msh.rs` reads both with the project's two readers
and requires the same nodes, elements and named sets, so each reader is
checked against the other on a file an independent tool wrote.

Gmsh's `.inp` export names the 8-node quadrangle CPS8 (plane stress) and adds
T3D3 line elements for the physical curves; the script renames CPS8 to S8 and
drops the line-element blocks and the element sets that listed them (their
node sets stay as *NSET), and appends a steel *SHELL SECTION of 0.05 m on the
plate, which is what a user does to read such a file as shells. Nothing else
is edited.

Run: pip install gmsh && python3 validation/tools/gmsh_reference.py
"""
import math
import os
import re

import gmsh

OUT = os.path.join(os.path.dirname(__file__), "..", "..", "crates", "fe-io", "tests", "data", "gmsh")


def mesh_options(size_max):
    """Gmsh options for 8-node quadrangles (MSH 4.1 ASCII, node sets saved)."""
    return {
        "Mesh.RecombineAll": 1,
        "Mesh.Algorithm": 8,
        "Mesh.ElementOrder": 2,
        "Mesh.SecondOrderIncomplete": 1,
        "Mesh.MeshSizeMax": size_max,
        "Mesh.MshFileVersion": 4.1,
        "Mesh.Binary": 0,
        "Mesh.SaveGroupsOfNodes": 1,
    }


def mesh_and_write(size_max, out, msh, raw_inp):
    """Mesh the current model with :func:`mesh_options`, write it as MSH 4.1 (`msh`) and as
    Gmsh's Abaqus export (`raw_inp`) into `out` (made the working folder, so that the .inp
    heading names the file relatively), finalize Gmsh and return its version."""
    for k, v in mesh_options(size_max).items():
        gmsh.option.setNumber(k, v)
    gmsh.model.mesh.generate(2)
    os.makedirs(out, exist_ok=True)
    os.chdir(out)
    gmsh.write(msh)
    gmsh.write(raw_inp)
    version = gmsh.__version__
    gmsh.finalize()
    return version


def abaqus_as_s8(text, curve_groups):
    """Gmsh's Abaqus export read as shells: the T3D3 blocks (keyword line and data lines)
    dropped, CPS8 renamed S8, and the element sets of the physical curves, which listed
    only those lines, dropped (their node sets stay)."""
    text = re.sub(r"\*ELEMENT, type=T3D3[^\n]*\n(?:[^*][^\n]*\n)*", "", text)
    text = text.replace("type=CPS8", "type=S8")
    for name in curve_groups:
        text = re.sub(r"\*ELSET,ELSET=" + name + r"\n(?:[^*][^\n]*\n)*", "", text)
    return text


def build():
    occ = gmsh.model.occ
    plate = occ.addDisk(0, 0, 0, 0.6, 0.6)
    bore = occ.addDisk(0, 0, 0, 0.15, 0.15)
    pins = [occ.addDisk(0.38 * math.cos(a), 0.38 * math.sin(a), 0, 0.07, 0.07)
            for a in (0.0, 2 * math.pi / 3, 4 * math.pi / 3)]
    cut, _ = occ.cut([(2, plate)], [(2, bore)] + [(2, p) for p in pins])
    occ.synchronize()
    surface = cut[0][1]
    gmsh.model.addPhysicalGroup(2, [surface], name="PLATE")
    curves = [c for _, c in gmsh.model.getBoundary([(2, surface)], oriented=False)]
    for c in curves:
        x0, y0, _, x1, y1, _ = gmsh.model.getBoundingBox(1, c)
        cx, cy, r = (x0 + x1) / 2, (y0 + y1) / 2, (x1 - x0) / 2
        if abs(r - 0.15) < 1e-3:
            gmsh.model.addPhysicalGroup(1, [c], name="BORE_A")
        elif abs(r - 0.07) < 1e-3:
            k = round((math.atan2(cy, cx) % (2 * math.pi)) / (2 * math.pi / 3)) % 3
            gmsh.model.addPhysicalGroup(1, [c], name=f"PIN{k + 1}")


def main():
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.model.add("carrier_plate")
    build()
    msh = "carrier_plate.msh"
    raw_inp = "carrier_plate_gmsh.inp"
    version = mesh_and_write(0.06, OUT, msh, raw_inp)
    with open(raw_inp) as f:
        text = f.read()
    os.remove(raw_inp)
    text = abaqus_as_s8(text, ("BORE_A", "PIN1", "PIN2", "PIN3"))
    with open("carrier_plate.inp", "w") as f:
        f.write(f"** written by Gmsh {version} (validation/tools/gmsh_reference.py); CPS8 renamed S8, T3D3 blocks and their ELSETs dropped\n")
        f.write(text)
        # the section an MSH file cannot carry (the test assigns the same one
        # to the MSH mesh with fe_io::assign_shell_section)
        f.write("*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1e11, 0.3\n*DENSITY\n7850\n"
                "*SHELL SECTION, ELSET=PLATE, MATERIAL=STEEL\n0.05\n")
    print("wrote", os.path.join(OUT, msh), "and carrier_plate.inp")


if __name__ == "__main__":
    main()
