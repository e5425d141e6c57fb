#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "common/partial_file.hpp"
#include "sim/run/simulation.hpp"

namespace sphlab {

// diagnostics.csv: one row per output time, SI units (s, J, kg m/s, kg m^2/s, m, kg/m^3).
// E_tot = E_kin + E_int + E_pot of the system now; E_accreted is the energy that left it with
// gas absorbed by point masses, so E_tot + E_accreted is what the scheme conserves.
// Written to a temporary name and renamed by commit(), so a reader never sees half a file;
// without commit() the temporary is removed.
class DiagnosticsCsv {
 public:
  explicit DiagnosticsCsv(std::filesystem::path path);
  // A resumed run's file: what the interrupted run had written (its checkpoint's copy).
  DiagnosticsCsv(std::filesystem::path path, std::string_view written_before);

  void write(const Diagnostics& d, long steps, std::size_t particles);
  void commit() { file_.commit(); }
  std::string text_so_far() { return file_.text_so_far(); }

 private:
  PartialTextFile file_;
};

}  // namespace sphlab
