#pragma once

// A snapshot in the formats of tools that do not read SWIFT's HDF5: GADGET's format-1 binary
// (SPLASH's `-f gadget`) and a labelled CSV table. Both hold positions in the simulation's frame
// (the snapshot's box coordinates less its shift).
#include <string>

#include "sim/io/snapshot.hpp"

namespace sphlab::io {

// GADGET format 1 (the GADGET-2 user guide, Springel 2005): Fortran records, little-endian, of
// the 256-byte header and the blocks POS, VEL, ID, MASS (every particle), then U, RHO and HSML
// (gas only), floats in single precision as GADGET-1 files are. Gas is type 0, point masses
// type 5. HSML is the kernel's support radius, GADGET's own convention, which SPLASH halves
// on reading to its h (support 2h).
std::string gadget_format1(const Snapshot& snapshot);

// One row per particle, gas then point masses, with a header line of names and SI units; the
// SPH columns of a point mass are empty.
std::string csv_table(const Snapshot& snapshot);

}  // namespace sphlab::io
