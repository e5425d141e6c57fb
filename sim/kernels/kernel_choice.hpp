#pragma once

#include <string_view>

#include "sim/kernels/cubic_spline.hpp"
#include "sim/kernels/poly6.hpp"
#include "sim/kernels/spiky.hpp"
#include "sim/kernels/wendland_c2.hpp"
#include "sim/kernels/wendland_c4.hpp"

namespace sphlab::kernels {

// The kernels a simulation can use, chosen at run time; the loops that use them stay templates
// on the kernel type (with_kernel below), so the choice costs one switch per sweep.
enum class KernelName { poly6, spiky, cubic_spline, wendland_c2, wendland_c4 };

// Which kernel sums the density and which one's gradient gives the pressure and viscous forces.
// The thesis's pair by default: poly6 for density (§3.5.1), spiky's gradient for pressure
// (§3.5.2).
struct KernelSelection {
  KernelName density = KernelName::poly6;
  KernelName gradient = KernelName::spiky;
};

constexpr std::string_view kernel_name(KernelName kernel) {
  switch (kernel) {
    case KernelName::poly6:
      return Poly6::name;
    case KernelName::spiky:
      return Spiky::name;
    case KernelName::cubic_spline:
      return CubicSpline::name;
    case KernelName::wendland_c2:
      return WendlandC2::name;
    case KernelName::wendland_c4:
      return WendlandC4::name;
  }
  return "?";
}

// Calls f(Kernel{}) with the kernel type that `kernel` names.
template <class F>
decltype(auto) with_kernel(KernelName kernel, F&& f) {
  switch (kernel) {
    case KernelName::spiky:
      return f(Spiky{});
    case KernelName::cubic_spline:
      return f(CubicSpline{});
    case KernelName::wendland_c2:
      return f(WendlandC2{});
    case KernelName::wendland_c4:
      return f(WendlandC4{});
    case KernelName::poly6:
      break;
  }
  return f(Poly6{});
}

}  // namespace sphlab::kernels
