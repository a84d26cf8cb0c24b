"""Opens a run's .pvd files in ParaView as a user would (File > Open), with pvpython.

    pvpython paraview_open.py OUT_DIR PARTICLES

Checks that ParaView's reader sees every frame of particles.pvd and walls.pvd with its time,
that the last frame has PARTICLES points with rolldem's point arrays, and that the walls have
polygons. Exits 1 with a message otherwise.
"""
import sys
import xml.etree.ElementTree as ET

from paraview.simple import OpenDataFile, UpdatePipeline


def fail(msg):
    print("FAIL: " + msg, file=sys.stderr)
    sys.exit(1)


out, particles = sys.argv[1], int(sys.argv[2])
names = ["id", "radius", "velocity", "angular_velocity", "displacement", "material",
         "initial_layer", "contact_count"]
for pvd in ("particles.pvd", "walls.pvd"):
    path = f"{out}/{pvd}"
    listed = [float(d.get("timestep")) for d in ET.parse(path).getroot().iter("DataSet")]
    reader = OpenDataFile(path)
    if reader is None:
        fail(f"ParaView could not open {path}")
    times = list(reader.TimestepValues)
    if times != listed:
        fail(f"{pvd}: ParaView sees times {times}, the file lists {listed}")
    UpdatePipeline(time=times[-1], proxy=reader)
    info = reader.GetDataInformation()
    if pvd == "particles.pvd":
        arrays = [reader.PointData[k].GetName() for k in range(len(reader.PointData))]
        if info.GetNumberOfPoints() != particles or sorted(arrays) != sorted(names):
            fail(f"{pvd} at t = {times[-1]}: {info.GetNumberOfPoints()} points, arrays {arrays}")
    elif info.GetNumberOfCells() == 0:
        fail(f"{pvd}: no wall polygons")
print(f"paraview_open: ParaView opened particles.pvd and walls.pvd, {len(times)} frames each")
