"""Opens a sphlab snapshot with yt as its SWIFT frontend sees it, and prints one line of what
yt found, for the test to compare with the snapshot:

  yt FRONTEND N_GAS N_POINTS MAX_POSITION_ERROR_M LENGTH_UNIT_M MASS_UNIT_KG MAX_DENSITY_ERROR PROJECTED_MASS_KG

the largest position difference from the file's Coordinates after yt's unit conversion (m),
the largest relative density difference, and the gas mass in yt's projected column density
(the integral of its z projection over the image).

usage: check_yt.py SNAPSHOT PIXELS"""
import sys

import h5py
import numpy as np
import yt

yt.set_log_level(40)  # warnings and errors only
snapshot, pixels = sys.argv[1], int(sys.argv[2])

ds = yt.load(snapshot)
with h5py.File(snapshot, "r") as f:
    order_file = np.argsort(f["PartType0/ParticleIDs"][...])
    coordinates = f["PartType0/Coordinates"][...][order_file]
    density = f["PartType0/Density"][...][order_file]

data = ds.all_data()
order = np.argsort(data["PartType0", "ParticleIDs"].value)
positions = data["PartType0", "Coordinates"].to("m").value[order]
rho = data["gas", "density"].to("kg/m**3").value[order]
# yt lists a type's "Masses" as "Mass"
n_points = data["PartType5", "Mass"].shape[0] if ("PartType5", "Mass") in ds.field_list else 0

projection = yt.ProjectionPlot(ds, "z", ("gas", "density"), buff_size=(pixels, pixels))
image = projection.frb["gas", "density"].to("kg/m**2").value
width = projection.frb.bounds
pixel_area = (float(width[1] - width[0]) / pixels) * (float(width[3] - width[2]) / pixels)
pixel_area = ds.quan(pixel_area, "code_length**2").to("m**2").value

print("yt", type(ds).__name__, positions.shape[0], n_points,
      np.max(np.abs(positions - coordinates)), ds.length_unit.to("m").value,
      ds.mass_unit.to("kg").value, np.max(np.abs(rho / density - 1)), image.sum() * pixel_area)
