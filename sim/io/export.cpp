#include "sim/io/export.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <limits>

namespace sphlab::io {

namespace {

// A Fortran unformatted sequential record: its byte count, the bytes, the count again.
class Records {
 public:
  template <class T>
  void record(const std::vector<T>& values) {
    const auto bytes = values.size() * sizeof(T);
    if (bytes > std::numeric_limits<std::uint32_t>::max())
      throw SnapshotError("too many particles for a GADGET format-1 record (4 GiB at most)");
    const auto size = static_cast<std::uint32_t>(bytes);
    append(&size, sizeof size);
    append(values.data(), bytes);
    append(&size, sizeof size);
  }
  std::string take() { return std::move(bytes_); }

 private:
  void append(const void* data, std::size_t size) {
    bytes_.append(static_cast<const char*>(data), size);
  }
  std::string bytes_;
};

// GADGET's io_header, field by field into 256 bytes (no compiler padding to worry about).
class Header {
 public:
  template <class T>
  void put(const T& value) {
    std::memcpy(bytes_.data() + used_, &value, sizeof value);
    used_ += sizeof value;
  }
  std::vector<char> bytes() const { return {bytes_.begin(), bytes_.end()}; }

 private:
  std::array<char, 256> bytes_{};
  std::size_t used_ = 0;
};

std::vector<char> gadget_header(const Snapshot& s) {
  const std::array<std::int32_t, 6> count{static_cast<std::int32_t>(s.gas.size()), 0, 0, 0, 0,
                                          static_cast<std::int32_t>(s.points.size())};
  std::array<std::uint32_t, 6> total{};
  std::copy(count.begin(), count.end(), total.begin());
  Header h;
  h.put(count);                      // npart
  h.put(std::array<double, 6>{});    // massarr: every particle's mass is in MASS
  h.put(s.time);                     // time
  h.put(0.0);                        // redshift
  h.put(std::int32_t{0});            // flag_sfr
  h.put(std::int32_t{0});            // flag_feedback
  h.put(total);                      // npartTotal
  h.put(std::int32_t{0});            // flag_cooling: no Ne, Nh blocks
  h.put(std::int32_t{1});            // num_files
  h.put(s.box_size.maxCoeff());      // BoxSize
  h.put(0.0);                        // Omega0
  h.put(0.0);                        // OmegaLambda
  h.put(1.0);                        // HubbleParam: lengths and masses without h factors
  h.put(std::int32_t{0});            // flag_stellarage
  h.put(std::int32_t{0});            // flag_metals
  h.put(std::array<std::uint32_t, 6>{});  // npartTotalHighWord
  h.put(std::int32_t{0});            // flag_entropy_instead_u: U is the internal energy
  return h.bytes();
}

template <class Get>
std::vector<float> vectors(const Snapshot& s, Get get) {
  std::vector<float> out;
  out.reserve(3 * (s.gas.size() + s.points.size()));
  const auto add = [&](const Vec3& v) {
    for (int k = 0; k < 3; ++k) out.push_back(static_cast<float>(v[k]));
  };
  for (std::size_t i = 0; i < s.gas.size(); ++i) add(get(s.gas, i));
  for (std::size_t i = 0; i < s.points.size(); ++i) add(get(s.points, i));
  return out;
}

std::vector<float> singles(const std::vector<double>& values) {
  return {values.begin(), values.end()};
}

template <class Id>
std::vector<Id> ids(const Snapshot& s) {
  std::vector<Id> out(s.gas.id.begin(), s.gas.id.end());
  out.insert(out.end(), s.points.id.begin(), s.points.id.end());
  return out;
}

}  // namespace

std::string gadget_format1(const Snapshot& s) {
  Records file;
  file.record(gadget_header(s));
  file.record(vectors(s, [&](const auto& p, std::size_t i) -> Vec3 { return p.position[i] - s.shift; }));
  file.record(vectors(s, [](const auto& p, std::size_t i) -> Vec3 { return p.velocity[i]; }));
  // GADGET's IDs are 32-bit unless it was built with LONGIDS; 64 bits only when they must be.
  std::uint64_t largest = 0;
  for (std::uint64_t id : s.gas.id) largest = std::max(largest, id);
  for (std::uint64_t id : s.points.id) largest = std::max(largest, id);
  if (largest <= std::numeric_limits<std::uint32_t>::max())
    file.record(ids<std::uint32_t>(s));
  else
    file.record(ids<std::uint64_t>(s));
  std::vector<float> masses = singles(s.gas.mass);
  for (double m : s.points.mass) masses.push_back(static_cast<float>(m));
  file.record(masses);
  if (s.gas.size() > 0) {
    file.record(singles(s.gas.internal_energy));
    file.record(singles(s.gas.density));
    file.record(singles(s.gas.smoothing_length));
  }
  return file.take();
}

std::string csv_table(const Snapshot& s) {
  std::string out =
      "type,id,body,x [m],y [m],z [m],vx [m/s],vy [m/s],vz [m/s],mass [kg],"
      "smoothing_length [m],density [kg/m^3],internal_energy [J/kg],pressure [Pa]\n";
  for (std::size_t i = 0; i < s.gas.size(); ++i) {
    const Vec3 x = s.gas.position[i] - s.shift;
    const Vec3& v = s.gas.velocity[i];
    out += fmt::format("0,{},{},{},{},{},{},{},{},{},{},{},{},{}\n", s.gas.id[i], s.gas.body[i],
                       x[0], x[1], x[2], v[0], v[1], v[2], s.gas.mass[i],
                       s.gas.smoothing_length[i], s.gas.density[i], s.gas.internal_energy[i],
                       s.gas.pressure[i]);
  }
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    const Vec3 x = s.points.position[i] - s.shift;
    const Vec3& v = s.points.velocity[i];
    out += fmt::format("5,{},{},{},{},{},{},{},{},{},,,,\n", s.points.id[i], s.points.body[i], x[0],
                       x[1], x[2], v[0], v[1], v[2], s.points.mass[i]);
  }
  return out;
}

}  // namespace sphlab::io
