#pragma once

// The relax cache's key: everything ic::relax_body reads, written exactly.
#include <string>

#include "sim/ic/relax.hpp"
#include "sim/ic/sphere.hpp"
#include "sim/run/config.hpp"

namespace sphlab::ic {

// The text that identifies a relaxed body: the lattice it starts from (every field of `sphere`),
// the whole physics configuration the relaxation runs with, and the relaxation's settings. Each
// struct is written through a structured binding of all its members, so a member added to any
// of them does not compile until it is written here too: the key cannot silently leave out an
// input. A body with an imposed internal-energy profile (a function) has no key: std::nullopt.
std::optional<std::string> relaxation_key(const SphereSpec& sphere, const PhysicsConfig& physics,
                                          const RelaxSettings& relax);

}  // namespace sphlab::ic
