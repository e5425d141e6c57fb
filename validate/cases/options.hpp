#pragma once

// How `sphlab validate` runs its cases: the resolution tier and, for tests only, a deliberate
// fault in a physics routine that the matching case must detect.
namespace sphlab::validation {

// quick: the reduced resolution of `--quick` (the whole set in about a minute on two cores);
// full: the nightly resolution. The tests use smaller settings through each case's settings.
enum class Tier { quick, full };

// A deliberately broken physics routine, for tests/validate to prove that each case can fail.
// Nothing outside the tests sets it: the command line has no flag for it and scenes never reach
// the validation cases.
enum class Fault {
  none,
  kernel_normalisation,  // poly6 evaluated with its normalisation 1 % too large
  weak_pressure,         // the equation of state returns 20 % too little pressure
  slow_sound,            // the isothermal sound speed halved (pressure a quarter of what it should)
  strong_gravity,        // self-gravity 20 % too strong (G 1.2 times its value)
  heavy_planet,          // the planet pulls with three times its mass
  drag_left_on,          // the relaxation's velocity drag left switched on in the runs
};

struct Options {
  Tier tier = Tier::quick;
  Fault fault = Fault::none;
};

}  // namespace sphlab::validation
