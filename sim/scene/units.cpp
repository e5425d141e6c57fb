#include "sim/scene/units.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <utility>

#include "common/constants.hpp"

namespace sphlab {

namespace {

using Entry = std::pair<std::string_view, double>;

template <std::size_t N>
std::optional<double> lookup(const std::array<Entry, N>& table, std::string_view name) {
  for (const auto& [unit, value] : table)
    if (unit == name) return value;
  return std::nullopt;
}

constexpr std::array<Entry, 6> lengths{{{"m", 1.0},
                                        {"km", 1e3},
                                        {"R_earth", constants::R_earth},
                                        {"R_sun", 6.957e8},
                                        {"AU", constants::AU},
                                        {"pc", constants::parsec}}};
constexpr std::array<Entry, 5> masses{{{"kg", 1.0},
                                       {"g", 1e-3},
                                       {"M_moon", constants::M_moon},
                                       {"M_earth", constants::M_earth},
                                       {"M_sun", constants::M_sun}}};
constexpr std::array<Entry, 7> times{{{"s", 1.0},
                                      {"min", 60.0},
                                      {"h", 3600.0},
                                      {"day", 86400.0},
                                      {"yr", constants::year},
                                      {"kyr", 1e3 * constants::year},
                                      {"Myr", 1e6 * constants::year}}};
constexpr std::array<Entry, 3> velocities{{{"m/s", 1.0}, {"km/s", 1e3}, {"km/h", 1e3 / 3600.0}}};

}  // namespace

std::optional<double> length_unit(std::string_view name) { return lookup(lengths, name); }
std::optional<double> mass_unit(std::string_view name) { return lookup(masses, name); }
std::optional<double> time_unit(std::string_view name) { return lookup(times, name); }
std::optional<double> velocity_unit(std::string_view name) { return lookup(velocities, name); }

std::string format_duration(double seconds) {
  const double a = std::abs(seconds);
  const char* unit = "s";
  double value = seconds;
  if (a >= 1e6 * constants::year) {
    unit = "Myr";
    value = seconds / (1e6 * constants::year);
  } else if (a >= 1e3 * constants::year) {
    unit = "kyr";
    value = seconds / (1e3 * constants::year);
  } else if (a >= constants::year) {
    unit = "yr";
    value = seconds / constants::year;
  } else if (a >= 2 * 86400.0) {
    unit = "days";
    value = seconds / 86400.0;
  } else if (a >= 3600.0) {
    unit = "h";
    value = seconds / 3600.0;
  } else if (a >= 120.0) {
    unit = "min";
    value = seconds / 60.0;
  }
  char text[64];
  std::snprintf(text, sizeof text, "%.2f %s", value, unit);
  return text;
}

}  // namespace sphlab
