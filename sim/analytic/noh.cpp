#include "sim/analytic/noh.hpp"

namespace sphlab::analytic {

NohState Noh::state(double r, double time) const {
  if (r < shock_radius(time))
    return {post_shock_density(), 0, (gamma - 1) * post_shock_density() * 0.5 * speed * speed};
  const double focus = 1 + speed * time / r;
  return {density * focus * focus, -speed, 0};
}

}  // namespace sphlab::analytic
