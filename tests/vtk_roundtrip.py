"""Reads a run's VTK output back with VTK's own XML readers and compares it with the run's state.

    python3 vtk_roundtrip.py SCENE.toml OUT_DIR
    python3 vtk_roundtrip.py --partial OUT_DIR     (a run killed part way)

OUT_DIR holds the run of SCENE (tests/scenes/vtk.toml: one stage that saves final.csv, no
reset_reference, [render] absent, so 8 layers). Checks: both .pvd files list every frame with
increasing times; every .vtp reads without error and has the points, cells and arrays rolldem
documents; frame 0 is the reference state (displacement 0); the last frame is the saved pack
(positions, velocities, angular velocities, radii, materials: bit for bit, the pack has 17
digits); displacement = x - frame 0's x; initial_layer = the renderer's bands of frame 0's
heights; contact_count = a brute-force count over the pack's particles and walls; each wall
polygon lies on its plane at the frame's time. Exits 1 with a message on the first mismatch.
"""
import sys
import tomllib
import xml.etree.ElementTree as ET
from pathlib import Path

from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
import numpy as np

LAYERS = 8


def fail(msg):
    print("FAIL: " + msg, file=sys.stderr)
    sys.exit(1)


def collection(path):
    root = ET.parse(path).getroot()
    if root.get("type") != "Collection":
        fail(f"{path}: not a VTK Collection")
    sets = root.find("Collection").findall("DataSet")
    return [(float(d.get("timestep")), d.get("file")) for d in sets]


def read(path):
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(str(path))
    reader.Update()
    if reader.GetErrorCode() != 0 or not reader.GetOutput():
        fail(f"{path}: VTK could not read it (error {reader.GetErrorCode()})")
    return reader.GetOutput()


def array(data, attributes, name, components, vtk_type):
    a = attributes.GetArray(name)
    if a is None:
        fail(f"no array {name}")
    if a.GetNumberOfComponents() != components or a.GetDataTypeAsString() != vtk_type:
        fail(f"{name}: {a.GetNumberOfComponents()} x {a.GetDataTypeAsString()}, "
             f"expected {components} x {vtk_type}")
    return vtk_to_numpy(a)


def read_pack(path):
    time, walls, rows = None, {}, []
    for line in Path(path).read_text().splitlines():
        if line.startswith("# time "):
            time = float(line.split()[2])
        elif line.startswith("# wall "):
            parts = line.split()
            walls[parts[2]] = np.array([float(v) for v in parts[3:6]])
        elif line and not line.startswith("#") and not line.startswith("id,"):
            rows.append(line.split(","))
    return time, walls, rows


def main(scene_path, out):
    out = Path(out)
    scene = tomllib.loads(Path(scene_path).read_text())
    materials = [m["name"] for m in scene["materials"]]
    scene_walls = scene.get("walls", [])
    every = scene["output"]["vtk_every"]

    frames = collection(out / "particles.pvd")
    wall_frames = collection(out / "walls.pvd")
    duration = sum(s["duration"] for s in scene["stages"])
    if len(frames) < duration / every:
        fail(f"particles.pvd lists {len(frames)} frames, expected at least {duration / every:.0f}")
    times = [t for t, _ in frames]
    if times[0] != 0 or any(b <= a for a, b in zip(times, times[1:])):
        fail(f"particles.pvd: times not increasing from 0: {times}")
    # Frame k at the first step at or after k * vtk_every (the last one ends the stage).
    if any(not (0 <= t - k * every < 0.1 * every) for k, t in enumerate(times[:-1])):
        fail(f"particles.pvd: frames not every vtk_every = {every}: {times}")
    for k, (t, f) in enumerate(frames):
        if f != f"vtk/particles_{k:05d}.vtp":
            fail(f"particles.pvd entry {k} names {f}")
    if [t for t, _ in wall_frames] != times:
        fail("walls.pvd and particles.pvd list different times")

    pack_time, pack_walls, rows = read_pack(out / "final.csv")
    n = len(rows)
    if times[-1] != pack_time:
        fail(f"last frame at t = {times[-1]!r}, the saved pack at {pack_time!r}")

    first = None
    for k, (t, f) in enumerate(frames):
        d = read(out / f)
        if d.GetNumberOfPoints() != n or d.GetNumberOfVerts() != n or d.GetNumberOfPolys() != 0:
            fail(f"{f}: {d.GetNumberOfPoints()} points, {d.GetNumberOfVerts()} vertices; "
                 f"expected {n} of each")
        pd = d.GetPointData()
        fields = {
            "x": vtk_to_numpy(d.GetPoints().GetData()),
            "id": array(d, pd, "id", 1, "int"),
            "radius": array(d, pd, "radius", 1, "double"),
            "velocity": array(d, pd, "velocity", 3, "double"),
            "angular_velocity": array(d, pd, "angular_velocity", 3, "double"),
            "displacement": array(d, pd, "displacement", 3, "double"),
            "material": array(d, pd, "material", 1, "int"),
            "initial_layer": array(d, pd, "initial_layer", 1, "int"),
            "contact_count": array(d, pd, "contact_count", 1, "int"),
        }
        if fields["x"].dtype != np.float64:
            fail(f"{f}: points are {fields['x'].dtype}, not Float64")
        if d.GetFieldData().GetArray("TimeValue").GetValue(0) != t:
            fail(f"{f}: TimeValue differs from the .pvd's time {t!r}")
        if not np.array_equal(fields["id"], np.arange(n)):
            fail(f"{f}: points not in id order")
        if first is None:
            first = fields
            if np.any(fields["displacement"] != 0):
                fail(f"{f}: the reference state has a non-zero displacement")
        if not np.array_equal(fields["displacement"], fields["x"] - first["x"]):
            fail(f"{f}: displacement != x - x of frame 0 (the reference)")
        if not np.array_equal(fields["initial_layer"], first["initial_layer"]):
            fail(f"{f}: initial_layer changed during the run")
        check_walls(out / wall_frames[k][1], scene_walls, t)
        last = fields

    # The renderer's layers: bands of the reference height, 0 at the bottom.
    z = first["x"][:, 2]
    zscale = LAYERS / (z.max() - z.min())
    bands = np.clip(((z - z.min()) * zscale).astype(np.int64), 0, LAYERS - 1)
    if not np.array_equal(first["initial_layer"], bands):
        fail("initial_layer differs from the bands of the reference height")
    if len(set(bands)) < LAYERS // 2:
        fail(f"only layers {sorted(set(bands))} occur")

    # The last frame is the saved state.
    col = {name: i for i, name in enumerate(
        "id,name,material,radius,x,y,z,vx,vy,vz,wx,wy,wz".split(","))}
    num = lambda names: np.array([[float(r[col[c]]) for c in names] for r in rows])
    expect = {
        "x": num(["x", "y", "z"]),
        "velocity": num(["vx", "vy", "vz"]),
        "angular_velocity": num(["wx", "wy", "wz"]),
        "radius": num(["radius"])[:, 0],
        "material": np.array([materials.index(r[col["material"]]) for r in rows]),
    }
    for name, value in expect.items():
        if not np.array_equal(last[name], value):
            worst = np.max(np.abs(last[name] - value))
            fail(f"last frame's {name} differs from the saved state (by up to {worst:g})")

    # Contacts: every touching pair and wall, by brute force over the saved state.
    x, r = expect["x"], expect["radius"]
    d2 = ((x[:, None, :] - x[None, :, :]) ** 2).sum(axis=2)
    touching = d2 < (r[:, None] + r[None, :]) ** 2
    np.fill_diagonal(touching, False)
    count = touching.sum(axis=1)
    for w in scene_walls:
        normal = np.array(w["normal"], dtype=float)
        normal /= np.linalg.norm(normal)
        count += ((x - pack_walls[w["name"]]) @ normal < r).astype(np.int64)
    if not np.array_equal(last["contact_count"], count):
        bad = np.nonzero(last["contact_count"] != count)[0]
        fail(f"contact_count differs from a brute-force count for particles {bad[:10]}")
    if count.sum() < n:
        fail(f"only {count.sum()} contacts among {n} settled particles")

    print(f"vtk_roundtrip: {len(frames)} frames of {n} particles and {len(scene_walls)} walls read "
          f"back with VTK; the last frame equals the saved state, contacts {count.sum()}")


def check_walls(path, scene_walls, t):
    d = read(path)
    if d.GetNumberOfPolys() != len(scene_walls):
        fail(f"{path}: {d.GetNumberOfPolys()} wall polygons, expected {len(scene_walls)}")
    points = vtk_to_numpy(d.GetPoints().GetData())
    index = array(d, d.GetCellData(), "wall", 1, "int")
    normals = array(d, d.GetCellData(), "normal", 3, "double")
    polys = d.GetPolys()
    polys.InitTraversal()
    from vtkmodules.vtkCommonCore import vtkIdList
    ids = vtkIdList()
    for c in range(d.GetNumberOfPolys()):
        polys.GetNextCell(ids)
        w = scene_walls[index[c]]
        normal = np.array(w["normal"], dtype=float)
        normal /= np.linalg.norm(normal)
        point = np.array(w["point"]) + t * np.array(w.get("velocity", [0, 0, 0]))
        if ids.GetNumberOfIds() < 3 or np.max(np.abs(normals[c] - normal)) > 1e-15:
            fail(f"{path}: polygon {c} of wall {w['name']}: {ids.GetNumberOfIds()} points, "
                 f"normal {normals[c]}")
        for k in range(ids.GetNumberOfIds()):
            q = points[ids.GetId(k)]
            if abs((q - point) @ normal) > 1e-12:
                fail(f"{path}: wall {w['name']} at t = {t}: vertex {q} is off its plane")


def partial(out):
    """A run stopped at any moment: each .pvd parses and names only complete, readable frames."""
    out = Path(out)
    frames = collection(out / "particles.pvd")
    for _, f in frames + collection(out / "walls.pvd"):
        read(out / f)
    print(f"vtk_roundtrip: the stopped run's .pvd files list {len(frames)} readable frames")


if __name__ == "__main__":
    if sys.argv[1] == "--partial":
        partial(sys.argv[2])
    else:
        main(sys.argv[1], sys.argv[2])
