"""Reads a sphlab snapshot with h5py as a SWIFT user would: every group, attribute and dataset
the layout promises is there, and every array equals the one the test wrote beside it
(REFERENCE/PartTypeN_Name.bin, the writer's own values in the file's types).

usage: check_h5py.py SNAPSHOT REFERENCE_FOLDER"""
import os
import sys

import h5py
import numpy as np

snapshot, reference = sys.argv[1], sys.argv[2]
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)


f = h5py.File(snapshot, "r")
header = f["Header"].attrs
check(header["Code"].decode("utf-8") == "SWIFT", "Header/Code is the fixed-length string SWIFT")
for name, size in [("BoxSize", 3), ("Time", 1), ("Redshift", 1), ("Scale-factor", 1),
                   ("Dimension", 1), ("NumPart_ThisFile", 6), ("NumPart_Total", 6),
                   ("NumPart_Total_HighWord", 6), ("MassTable", 6), ("Flag_Entropy_ICs", 6),
                   ("NumFilesPerSnapshot", 1)]:
    check(name in header and np.size(header[name]) == size, f"Header/{name} of {size}")
check(int(header["Dimension"][0]) == 3, "Dimension 3")
check(b"sphlab" in header["RunName"], "RunName names sphlab")
check(f["Code"].attrs["Code"].decode() == "sphlab", "/Code names sphlab")
units = f["Units"].attrs
for name, value in [("Unit mass in cgs (U_M)", 1000.0), ("Unit length in cgs (U_L)", 100.0),
                    ("Unit time in cgs (U_t)", 1.0), ("Unit current in cgs (U_I)", 1.0),
                    ("Unit temperature in cgs (U_T)", 1.0)]:
    check(float(units[name][0]) == value, f"Units/{name} = {value}")
check(int(f["Cosmology"].attrs["Cosmological run"][0]) == 0, "not a cosmological run")
check(int(f["Policy"].attrs["cosmological integration"][0]) == 0, "no cosmological integration")
check(int(f["RuntimePars"].attrs["PeriodicBoundariesOn"][0]) == 0, "not periodic")
check(len(f["Parameters"].attrs["Scene (TOML)"]) > 0, "the resolved scene")
check(b"support radius" in f["HydroScheme"].attrs["Smoothing length convention"],
      "the smoothing-length convention")
for name in ["Viscosity alpha", "Viscosity beta", "Viscosity eta2", "Equation of state",
             "Density kernel", "Gradient kernel"]:
    check(name in f["HydroScheme"].attrs, f"HydroScheme/{name}")

unit_attributes = ["U_M exponent", "U_L exponent", "U_t exponent", "U_I exponent",
                   "U_T exponent", "a-scale exponent", "h-scale exponent",
                   "Conversion factor to CGS (not including cosmological corrections)",
                   "Description"]
expected = {
    "PartType0": ["Coordinates", "Velocities", "Masses", "SmoothingLength", "Density",
                  "InternalEnergy", "Pressure", "ParticleIDs", "BodyIndex", "TimeBin"],
    "PartType5": ["Coordinates", "Velocities", "Masses", "ParticleIDs", "Radius", "Spin"],
}
counts = header["NumPart_ThisFile"]
compared = 0
for group, names in expected.items():
    n = int(counts[int(group[-1])])
    for name in names:
        path = f"{group}/{name}"
        if path not in f:
            failures.append(f"missing {path}")
            continue
        data = f[path]
        check(data.shape[0] == n, f"{path} has {n} rows")
        for attribute in unit_attributes:
            check(attribute in data.attrs, f"{path} attribute {attribute}")
        reference_file = os.path.join(reference, f"{group}_{name}.bin")
        values = np.fromfile(reference_file, dtype=data.dtype.newbyteorder("<")).reshape(data.shape)
        check(np.array_equal(data[...], values), f"{path} equals what was written")
        compared += 1
check(f["PartType0/Density"].attrs["U_L exponent"][0] == -3, "density is per cubic length")

if failures:
    print("h5py:", "; ".join(failures))
    sys.exit(1)
print("h5py ok", int(counts[0]), int(counts[5]), compared)
