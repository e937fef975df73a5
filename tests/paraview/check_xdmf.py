#!/usr/bin/env python3
"""ParaView opens what `hvi simulate` writes (ctest ParaView.Xdmf, label paraview).

Two halves in one file:
  driver (/usr/bin/python3, h5py): runs a short `hvi simulate`, reads the
    expected counts and values from the HDF5 snapshots into expected.json and
    runs this file again under pvpython with --paraview;
  --paraview (pvpython): opens particles.xdmf and plate.xdmf with ParaView's
    default reader for .xdmf (OpenDataFile: the Xdmf3 "XDMF Reader") and with
    the legacy XDMFReader, updates the pipeline at the last snapshot and
    checks points, cells, cell types, hexahedron volumes, times and field
    values against expected.json. No rendering. The plate files are float32 /
    int32, chunked and gzipped (docs/simulate.md): the driver checks that they
    are, so the readers are shown to read them so.

  /usr/bin/python3 tests/paraview/check_xdmf.py --hvi build/release/bin/hvi \
      --pvpython pvpython --scene data/scenes/default.toml --out /tmp/pv_check
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import time

VTK_POLY_VERTEX = 2
VTK_HEXAHEDRON = 12


def fail(msg):
    print(f"check_xdmf: FAIL: {msg}", file=sys.stderr)
    sys.exit(1)


def close(a, b, what):
    a, b = list(a), list(b)
    if len(a) != len(b) or any(abs(x - y) > 1e-12 * max(1.0, abs(y)) for x, y in zip(a, b)):
        fail(f"{what}: ParaView {a} != HDF5 {b}")


# ----------------------------------------------------------------- driver (h5py)


def check_plate_storage(f, types):
    # float32 / int32, byte shuffle + gzip (sim/output/plate.hpp).
    for name, dtype in types.items():
        d = f[name]
        if d.dtype != dtype or d.dtype.byteorder not in ("<", "="):
            fail(f"{f.filename}:/{name} is {d.dtype.str}, expected little-endian {dtype}")
        if d.chunks is None or d.compression != "gzip" or not d.shuffle:
            fail(f"{f.filename}:/{name}: chunks {d.chunks}, compression {d.compression}, "
                 f"shuffle {d.shuffle}; expected chunked, shuffled and gzipped")


def expectations(out):
    import h5py
    import numpy as np

    snaps = os.path.join(out, "snapshots")
    names = sorted(os.listdir(snaps))
    particles = [n for n in names if n.startswith("particles_")]
    plates = [n for n in names if n.startswith("plate_") and n != "plate_mesh.h5"]
    if not particles or len(particles) != len(plates):
        fail(f"expected as many particle as plate snapshots, got {names}")
    exp = {"out": os.path.abspath(out)}
    with open(os.path.join(out, "summary.json")) as f:
        exp["summary_elements"] = json.load(f)["elements"]

    times = []
    for n in particles:
        with h5py.File(os.path.join(snaps, n)) as f:
            times.append(float(f.attrs["time_s"]))
    exp["times"] = times
    with h5py.File(os.path.join(snaps, particles[-1])) as f:
        pos = f["position_m"][:]
        p = f["pressure_pa"][:]
        k = int(np.argmax(np.abs(p)))  # a particle with a non-trivial value
        exp["particles"] = {
            "n": int(pos.shape[0]),
            "index": k,
            "position_m": pos[k].tolist(),
            "pressure_pa": float(p[k]),
            "velocity_m_s": f["velocity_m_s"][k].tolist(),
        }
        if not np.array_equal(f["connectivity"][:], np.arange(pos.shape[0])):
            fail("particles: /connectivity is not 0..N-1")
    with h5py.File(os.path.join(snaps, "plate_mesh.h5")) as m:
        check_plate_storage(m, {"position_m": "float32", "hexahedron": "int32",
                                "grid_node": "int32", "grid_element": "int32"})
        xyz = m["position_m"][:]
        hexes = m["hexahedron"][:]
        ijk = m["grid_element"][:]
    with h5py.File(os.path.join(snaps, plates[-1])) as f:
        if abs(float(f.attrs["time_s"]) - times[-1]) > 0:
            fail("plate and particle snapshots at different times")
        check_plate_storage(f, {k: "float32" for k in (
            "displacement_m", "velocity_m_s", "strain_yy", "strain_zz", "strain_yz",
            "von_mises_pa")})
        u = f["displacement_m"][:]
        vm = f["von_mises_pa"][:]
        node = int(np.argmax(np.linalg.norm(u, axis=1)))
        cell = int(np.argmax(vm))
        if not (np.linalg.norm(u[node]) > 0 and vm[cell] > 0):
            fail("the plate has not moved at the last snapshot: nothing to compare")
        # Element size from the mesh (uniform grid): the volume each hexahedron must have.
        h = [float(np.min(np.diff(np.unique(xyz[:, d].astype(np.float64))))) for d in range(3)]
        exp["plate"] = {
            "nodes": int(xyz.shape[0]),
            "cells": int(hexes.shape[0]),
            "element_volume_m3": h[0] * h[1] * h[2],
            "element_size_min_m": min(h),
            "node": node,
            "node_position_m": xyz[node].tolist(),
            "displacement_m": u[node].tolist(),
            "velocity_m_s": f["velocity_m_s"][node].tolist(),
            "cell": cell,
            "cell_ijk": ijk[cell].tolist(),
            "von_mises_pa": float(vm[cell]),
            "strain_zz": float(f["strain_zz"][cell]),
        }
    return exp


def driver(a):
    if shutil.which(a.pvpython) is None:
        fail(f"pvpython not found ({a.pvpython}): install Debian's paraview and "
             "python3-paraview (scripts/install-deps.sh), then re-run cmake")
    try:
        import h5py  # noqa: F401
    except ImportError:
        fail(f"no h5py for {sys.executable}: install python3-h5py (scripts/install-deps.sh)")
    if os.path.isdir(a.out):
        shutil.rmtree(a.out)
    t0 = time.monotonic()
    cmd = [a.hvi, "simulate", a.scene, "--quiet", "--out", a.out,
           "--set", f"time.end_s={a.end_s}", "--set", f"time.snapshot_interval_s={a.end_s / 2}"]
    print("+", " ".join(cmd), flush=True)
    subprocess.run(cmd, check=True)
    t1 = time.monotonic()
    exp = expectations(a.out)
    path = os.path.join(a.out, "expected.json")
    with open(path, "w") as f:
        json.dump(exp, f, indent=1)
    cmd = [a.pvpython, "--force-offscreen-rendering", os.path.abspath(__file__), "--paraview", path]
    print("+", " ".join(cmd), flush=True)
    rc = subprocess.run(cmd).returncode
    t2 = time.monotonic()
    print(f"check_xdmf: simulate {t1 - t0:.1f} s, pvpython {t2 - t1:.1f} s")
    if rc != 0:
        fail(f"pvpython exited {rc}")
    print("check_xdmf: OK")


# ------------------------------------------------------------- pvpython half


def fetch(reader, t):
    from paraview import servermanager

    reader.UpdatePipeline(t)
    d = servermanager.Fetch(reader)
    if d.IsA("vtkMultiBlockDataSet"):
        d = d.GetBlock(0)
    return d


def check_times(reader, exp, what):
    close(reader.TimestepValues, exp["times"], f"{what}: time steps")


def check_particles(d, e, what):
    n = e["n"]
    if d.GetNumberOfPoints() != n or d.GetNumberOfCells() != n:
        fail(f"{what}: {d.GetNumberOfPoints()} points, {d.GetNumberOfCells()} cells; "
             f"expected {n} and {n} (one vertex cell a particle)")
    for c in range(n):
        if d.GetCellType(c) != VTK_POLY_VERTEX or d.GetCell(c).GetNumberOfPoints() != 1:
            fail(f"{what}: cell {c} is type {d.GetCellType(c)}, not a one-point poly-vertex")
    k = e["index"]
    close(d.GetPoint(k), e["position_m"], f"{what}: position of particle {k}")
    close([d.GetPointData().GetArray("pressure_pa").GetValue(k)], [e["pressure_pa"]],
          f"{what}: pressure_pa of particle {k}")
    close(d.GetPointData().GetArray("velocity_m_s").GetTuple3(k), e["velocity_m_s"],
          f"{what}: velocity_m_s of particle {k}")


def check_plate(d, e, summary_elements, what):
    if d.GetNumberOfPoints() != e["nodes"] or d.GetNumberOfCells() != e["cells"]:
        fail(f"{what}: {d.GetNumberOfPoints()} points, {d.GetNumberOfCells()} cells; "
             f"expected {e['nodes']} and {e['cells']}")
    if e["cells"] != summary_elements:
        fail(f"{what}: {e['cells']} hexahedra, summary.json says {summary_elements} elements")
    from vtk.numpy_interface import dataset_adapter as dsa

    types = {int(c) for c in set(dsa.WrapDataObject(d).CellTypes)}
    if types != {VTK_HEXAHEDRON}:
        fail(f"{what}: cell types {types}, expected only VTK_HEXAHEDRON ({VTK_HEXAHEDRON})")
    k = e["node"]
    close(d.GetPoint(k), e["node_position_m"], f"{what}: position of node {k}")
    pd, cd = d.GetPointData(), d.GetCellData()
    close(pd.GetArray("displacement_m").GetTuple3(k), e["displacement_m"],
          f"{what}: displacement_m of node {k}")
    close(pd.GetArray("velocity_m_s").GetTuple3(k), e["velocity_m_s"],
          f"{what}: velocity_m_s of node {k}")
    c = e["cell"]
    close([cd.GetArray("von_mises_pa").GetValue(c)], [e["von_mises_pa"]],
          f"{what}: von_mises_pa of cell {c} (element {e['cell_ijk']})")
    close([cd.GetArray("strain_zz").GetValue(c)], [e["strain_zz"]],
          f"{what}: strain_zz of cell {c}")


def check_hexahedra(d, e, what):
    # VTK corner order, from what ParaView read: corners 1, 3, 4 span the brick
    # from corner 0 with a positive volume, the element's; 2, 5, 6, 7 are the
    # sums (a wrong order gives a twisted, negative or degenerate cell).
    import numpy as np
    from vtk.util.numpy_support import vtk_to_numpy

    # The positions are float32 (rounded by up to eps/2 of the largest coordinate):
    # the tolerances are that rounding's, far below what a wrong order gives.
    raw = vtk_to_numpy(d.GetPoints().GetData())
    eps = float(np.finfo(raw.dtype).eps)
    pts = raw.astype(np.float64)
    conn = vtk_to_numpy(d.GetCells().GetConnectivityArray()).reshape(-1, 8)
    p = pts[conn]  # [E, 8, 3]
    e1, e3, e4 = p[:, 1] - p[:, 0], p[:, 3] - p[:, 0], p[:, 4] - p[:, 0]
    vol = np.einsum("ij,ij->i", e1, np.cross(e3, e4))
    v0 = e["element_volume_m3"]
    scale = float(np.abs(pts).max())
    rel = 1e-9 + 4.0 * eps * scale / e["element_size_min_m"]  # 3 edges and v0's own
    lo, hi = float(vol.min()), float(vol.max())
    if not (abs(lo - v0) <= rel * v0 and abs(hi - v0) <= rel * v0):
        fail(f"{what}: hexahedron volumes in [{lo:.6g}, {hi:.6g}] m^3, expected {v0:.6g} "
             f"(to {rel:.1e})")
    corner = {2: e1 + e3, 5: e1 + e4, 6: e1 + e3 + e4, 7: e3 + e4}
    for c, off in corner.items():
        if float(np.abs(p[:, c] - p[:, 0] - off).max()) > 4.0 * eps * scale:
            fail(f"{what}: hexahedron corner {c} is not where VTK's order puts it")


def paraview_half(path):
    from paraview import simple

    with open(path) as f:
        exp = json.load(f)
    out = exp["out"]
    t = exp["times"][-1]
    for name, check in (("particles.xdmf", "particles"), ("plate.xdmf", "plate")):
        file = os.path.join(out, name)
        default = simple.OpenDataFile(file)
        if default is None or default.GetXMLName() not in ("Xdmf3ReaderS", "Xdmf3ReaderT"):
            fail(f"{name}: ParaView's default reader is "
                 f"{default.GetXMLName() if default else None}, expected the Xdmf3 reader")
        for reader, label in ((default, default.GetXMLName()),
                              (simple.XDMFReader(FileNames=[file]), "XDMFReader (legacy)")):
            what = f"{name} with {label}"
            check_times(reader, exp, what)
            d = fetch(reader, t)
            if check == "particles":
                check_particles(d, exp["particles"], what)
            else:
                check_plate(d, exp["plate"], exp["summary_elements"], what)
                check_hexahedra(d, exp["plate"], what)
            print(f"{what}: {d.GetNumberOfPoints()} points, {d.GetNumberOfCells()} cells, "
                  f"{len(exp['times'])} times: OK", flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--paraview", metavar="EXPECTED_JSON", help="(internal) the pvpython half")
    ap.add_argument("--hvi")
    ap.add_argument("--pvpython", default="pvpython")
    ap.add_argument("--scene")
    ap.add_argument("--out")
    ap.add_argument("--end-s", type=float, default=2e-6, dest="end_s")
    a = ap.parse_args()
    if a.paraview:
        paraview_half(a.paraview)
    else:
        if not (a.hvi and a.scene and a.out):
            ap.error("--hvi, --scene and --out are required")
        driver(a)


if __name__ == "__main__":
    main()
