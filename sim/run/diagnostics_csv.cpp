#include "sim/run/diagnostics_csv.hpp"

#include <cstdio>
#include <utility>

namespace sphlab {

namespace {
constexpr std::string_view header =
    "t,dt,steps,particles,E_kin,E_int,E_pot,E_tot,p_x,p_y,p_z,L_x,L_y,L_z,"
    "E_accreted,mean_neighbours,h_min,h_max,rho_max\n";
}  // namespace

DiagnosticsCsv::DiagnosticsCsv(std::filesystem::path path) : file_(std::move(path), header) {}

DiagnosticsCsv::DiagnosticsCsv(std::filesystem::path path, std::string_view written_before)
    : file_(std::move(path), written_before) {}

void DiagnosticsCsv::write(const Diagnostics& d, long steps, std::size_t particles) {
  std::fprintf(file_.get(),
               "%.9e,%.6e,%ld,%zu,%.12e,%.12e,%.12e,%.12e,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e,%.12e,%.3f,"
               "%.6e,%.6e,%.6e\n",
               d.time, d.dt, steps, particles, d.kinetic_energy, d.internal_energy,
               d.potential_energy, d.total_energy(), d.momentum.x(), d.momentum.y(),
               d.momentum.z(), d.angular_momentum.x(), d.angular_momentum.y(),
               d.angular_momentum.z(), d.accreted_energy, d.mean_neighbours, d.min_smoothing_length,
               d.max_smoothing_length, d.max_density);
  std::fflush(file_.get());
}

}  // namespace sphlab
