#pragma once

// What a scene may ask of the simulator, checked in SI after the units are converted: each
// quantity finite and within the range of the astronomy this code models, and each gas body
// resolvable by the smoothing-length bounds it is given. Beyond these the arithmetic overflows
// (a radius of 1e100 m cubed), a run would never end (an end time of 1e308 h), or the set-up
// cannot settle (no particle finding a neighbour); the scene is refused before anything runs.
#include "sim/scene/scene.hpp"

namespace sphlab {

// The bounds, SI, each with the reason for its value.
namespace limits {
// Larger than any system the scenes model (a galaxy cluster is ~1e23 m across), small enough
// that a volume (x^3 ~ 1e75) and G M / x stay far inside double precision.
inline constexpr double max_length = 1e24;             // m
inline constexpr double max_mass = 1e46;               // kg, ~1e16 M_sun
inline constexpr double max_speed = 299792458.0;       // m/s: the code is Newtonian
inline constexpr double max_duration = 1e19;           // s, ~300 Gyr
inline constexpr double max_frames = 1e6;              // nine hours of video at 30 fps
// Steps a run may be estimated to need: at the ~100 steps a second of a laptop at 1e4 particles,
// about two weeks; a shipped scene needs a few thousand.
inline constexpr double max_steps = 1e8;
// Monaghan's alpha = 1, beta = 2 (thesis eq. 30); at a hundred times those the viscous time
// step (eq. 55) is a hundredth of the sound-crossing one and the flow is all viscosity.
inline constexpr double max_viscosity = 200;
// Gravity's softening in mean smoothing lengths: a body of N particles spans about
// (N / N_ngb)^(1/3) of them, ~250 at a billion, so a softening wider than a thousand is wider
// than any body: gravity switched off in all but name.
inline constexpr double max_softening_factor = 1e3;
}  // namespace limits

// Throws SceneError naming the file, the key, the value in the scene's units and the bound.
void check_physical_limits(const Scene& scene);

}  // namespace sphlab
