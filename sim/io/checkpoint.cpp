#include "sim/io/checkpoint.hpp"

#include <fmt/format.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <span>
#include <type_traits>

#include "common/partial_file.hpp"

namespace sphlab::io {

namespace {

constexpr std::string_view magic{"sphlab checkpoint\n", 18};
// Raised whenever the layout changes (a field added to what is written); a file of another
// version is refused rather than misread.
constexpr std::uint32_t format_version = 3;
constexpr std::uint32_t byte_order_mark = 0x01020304;
// Beyond what any machine holds: a count above it is damage, refused before allocating.
constexpr std::uint64_t max_elements = std::uint64_t{1} << 36;

static_assert(std::endian::native == std::endian::little || std::endian::native == std::endian::big);
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 is written as three doubles");

// FNV-1a, 64 bits: detects damage anywhere in the file (no adversary to resist here).
std::uint64_t fnv1a(std::string_view bytes) {
  std::uint64_t hash = 14695981039346656037ull;
  for (const char c : bytes) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ull;
  }
  return hash;
}

// Bytes of a damaged file shown in a message: printable ASCII as it is, the rest as \xNN, so
// the message stays one line whatever the file holds.
std::string printable(std::string_view bytes) {
  std::string out;
  for (const char c : bytes) {
    const auto u = static_cast<unsigned char>(c);
    out += u >= 0x20 && u < 0x7f ? std::string(1, c) : fmt::format("\\x{:02x}", u);
  }
  return out;
}

template <class T>
constexpr bool is_plain =
    std::is_arithmetic_v<T> || std::is_same_v<T, Vec3> || std::is_same_v<T, Mat3>;

// Each named field as: name length (u16), name, element size (u8), element count (u64), bytes.
class Writer {
 public:
  template <class T>
  void operator()(std::string_view name, const T& value) {
    if constexpr (is_plain<T>)
      raw(name, sizeof(T), 1, &value);
    else
      compound(name, value);
  }
  template <class T>
  void operator()(std::string_view name, const std::vector<T>& values) {
    static_assert(is_plain<T>);
    raw(name, sizeof(T), values.size(), values.data());
  }
  void operator()(std::string_view name, const std::string& text) {
    raw(name, 1, text.size(), text.data());
  }
  template <class T, std::size_t N>
  void operator()(std::string_view name, const std::array<T, N>& values) {
    raw(name, sizeof(T), N, values.data());
  }
  template <class T>
  void operator()(std::string_view name, const std::optional<T>& value) {
    const std::uint8_t present = value.has_value();
    (*this)(name, present);
    if (value) (*this)(name, *value);
  }

  std::string& bytes() { return bytes_; }

 private:
  template <class T>
  void compound(std::string_view name, const T& value);

  void raw(std::string_view name, std::size_t size, std::uint64_t count, const void* data) {
    const auto length = static_cast<std::uint16_t>(name.size());
    append(&length, sizeof length);
    bytes_.append(name);
    const auto element = static_cast<std::uint8_t>(size);
    append(&element, 1);
    append(&count, sizeof count);
    append(data, size * count);
  }
  void append(const void* data, std::size_t n) {
    bytes_.append(static_cast<const char*>(data), n);
  }

  std::string bytes_;
};

class Reader {
 public:
  Reader(std::string_view bytes, const std::filesystem::path& file) : rest_(bytes), file_(file) {}

  template <class T>
  void operator()(std::string_view name, T& value) {
    if constexpr (is_plain<T>) {
      const std::string_view data = field(name, sizeof(T), 1);
      std::memcpy(static_cast<void*>(&value), data.data(), sizeof(T));
      if constexpr (std::is_floating_point_v<T>)
        if (std::isnan(value)) fail(fmt::format("field '{}' is NaN", name));
    } else {
      compound(name, value);
    }
  }
  template <class T>
  void operator()(std::string_view name, std::vector<T>& values) {
    const std::string_view data = field(name, sizeof(T));
    values.resize(data.size() / sizeof(T));
    // An empty vector's data() may be null, which memcpy may not be given even for 0 bytes.
    if (!data.empty()) std::memcpy(static_cast<void*>(values.data()), data.data(), data.size());
  }
  void operator()(std::string_view name, std::string& text) { text = std::string(field(name, 1)); }
  template <class T, std::size_t N>
  void operator()(std::string_view name, std::array<T, N>& values) {
    std::memcpy(values.data(), field(name, sizeof(T), N).data(), sizeof(T) * N);
  }
  template <class T>
  void operator()(std::string_view name, std::optional<T>& value) {
    std::uint8_t present = 0;
    (*this)(name, present);
    value.reset();
    if (present > 1) fail(fmt::format("field '{}' is neither present nor absent", name));
    if (present) (*this)(name, value.emplace());
  }

  bool done() const { return rest_.empty(); }
  [[noreturn]] void fail(const std::string& what) const {
    throw CheckpointError(fmt::format("{}: not a usable checkpoint: {}", file_.string(), what));
  }

 private:
  template <class T>
  void compound(std::string_view name, T& value);

  // The next field, which must be `name` with elements of `size` bytes (and `count` of them,
  // when given); its bytes.
  std::string_view field(std::string_view name, std::size_t size,
                         std::optional<std::uint64_t> count = std::nullopt) {
    std::uint16_t length = 0;
    take(&length, sizeof length, name);
    if (length != name.size() || rest_.substr(0, length) != name)
      fail(fmt::format("expected field '{}', found '{}'", name,
                       printable(rest_.substr(0, std::min<std::size_t>(length, 40)))));
    rest_.remove_prefix(length);
    std::uint8_t element = 0;
    std::uint64_t n = 0;
    take(&element, 1, name);
    take(&n, sizeof n, name);
    if (element != size)
      fail(fmt::format("field '{}' has {}-byte elements, expected {}", name, element, size));
    if (count && n != *count)
      fail(fmt::format("field '{}' has {} elements, expected {}", name, n, *count));
    if (n > max_elements || n * size > rest_.size())
      fail(fmt::format("field '{}' is cut short ({} elements of {} bytes announced, {} bytes left)",
                       name, n, size, rest_.size()));
    const std::string_view data = rest_.substr(0, n * size);
    rest_.remove_prefix(n * size);
    return data;
  }
  void take(void* out, std::size_t n, std::string_view name) {
    if (rest_.size() < n) fail(fmt::format("the file ends inside field '{}'", name));
    std::memcpy(out, rest_.data(), n);
    rest_.remove_prefix(n);
  }

  std::string_view rest_;
  const std::filesystem::path& file_;
};

// The members of each compound type, once for writing and reading. The structured bindings
// name every member: a member added to one of these types does not compile until it is
// written here too, so a checkpoint cannot silently leave part of the state behind.
template <class Archive, class D>
void members(Archive& a, D& d) requires std::is_same_v<std::remove_const_t<D>, Diagnostics> {
  auto& [time, dt, kinetic, internal, potential, accreted, momentum, angular_momentum, mass,
         mass_moment, neighbours, h_min, h_max, rho_max] = d;
  a("time", time), a("dt", dt), a("kinetic energy", kinetic), a("internal energy", internal);
  a("potential energy", potential), a("accreted energy", accreted), a("momentum", momentum);
  a("angular momentum", angular_momentum), a("mass", mass), a("mass moment", mass_moment);
  a("mean neighbours", neighbours), a("h min", h_min), a("h max", h_max);
  a("rho max", rho_max);
}

template <class Archive, class S>
void members(Archive& a, S& s)
  requires std::is_same_v<std::remove_const_t<S>, Simulation::SteppingState>
{
  auto& [time, dt_previous, steps, last_active, potential, accreted_energy, accreted, sinks,
         balance, limits, cycle_start, cycle_length, tick, now, point_step, point_bin,
         tree_current] = s;
  a("time", time), a("previous dt", dt_previous), a("steps", steps);
  a("last active", last_active), a("potential energy", potential);
  a("accreted energy", accreted_energy), a("accreted particles", accreted);
  a("sinks formed", sinks), a("accretion mass balance", balance.mass);
  a("accretion momentum balance", balance.momentum), a("cfl limit", limits.cfl);
  a("force limit", limits.force), a("velocity limit", limits.velocity);
  a("cycle start", cycle_start), a("cycle length", cycle_length), a("tick", tick), a("now", now);
  a("point step", point_step), a("point bin", point_bin), a("tree current", tree_current);
}

template <class Archive, class P>
void members(Archive& a, P& p) requires std::is_same_v<std::remove_const_t<P>, PointMass> {
  auto& [name, position, velocity, acceleration, previous_acceleration, velocity_correction, mass,
         radius, softening, accretion_radius, spin, fixed, sink, body] = p;
  a("name", name), a("position", position), a("velocity", velocity);
  a("acceleration", acceleration), a("previous acceleration", previous_acceleration);
  a("velocity correction", velocity_correction), a("mass", mass), a("radius", radius);
  a("softening", softening), a("accretion radius", accretion_radius), a("spin", spin);
  a("fixed", fixed), a("sink", sink), a("body", body);
}

template <class Archive, class D>
void members(Archive& a, D& d) requires std::is_same_v<std::remove_const_t<D>, DriveResume> {
  auto& [output, first, last, first_step] = d;
  a("output", output), a("first", first), a("last", last), a("first step", first_step);
}

template <class Archive, class S>
void members(Archive& a, S& s)
  requires std::is_same_v<std::remove_const_t<S>, SnapshotSeries::Progress>
{
  auto& [next_due, last_output, written, bytes, seconds, point_id_base] = s;
  a("next due", next_due), a("last output", last_output), a("written", written);
  a("bytes", bytes), a("seconds", seconds), a("point id base", point_id_base);
}

template <class Archive, class G>
void members(Archive& a, G& gas) requires std::is_same_v<std::remove_const_t<G>, Particles> {
  const std::uint32_t field_count = std::tuple_size_v<decltype(particle_fields)>;
  std::uint32_t fields_in_file = field_count;
  a("particle fields", fields_in_file);
  if (fields_in_file != field_count)
    throw std::length_error(fmt::format("{} particle fields, this build has {}", fields_in_file,
                                        field_count));
  int k = 0;
  std::apply([&](auto... member) { (a(fmt::format("gas field {}", k++), gas.*member), ...); },
             particle_fields);
}

template <class Archive, class C>
void members(Archive& a, C& c) requires std::is_same_v<std::remove_const_t<C>, Checkpoint> {
  auto& [scene_toml, scene_file, threads, gas, points, stepping, drive, particle_steps,
         wall_seconds, diagnostics_csv, steps_log, snapshots, frames, camera_follows,
         camera_smoothed, camera_time] = c;
  a("scene", scene_toml), a("scene file", scene_file), a("threads", threads), a("gas", gas);
  std::uint64_t point_count = points.size();
  a("point masses", point_count);
  if constexpr (std::is_const_v<C>) {
    for (const auto& point : points) a("point mass", point);
  } else {
    // One at a time, not resized to the count first: a damaged count then fails at the first
    // point the file does not hold instead of allocating for all of them.
    for (std::uint64_t k = 0; k < point_count; ++k) a("point mass", points.emplace_back());
  }
  a("stepping", stepping), a("drive", drive), a("particle steps", particle_steps);
  a("wall seconds", wall_seconds), a("diagnostics.csv", diagnostics_csv);
  a("steps.log", steps_log), a("snapshots", snapshots), a("frames", frames);
  a("camera follows", camera_follows), a("camera smoothed", camera_smoothed);
  a("camera time", camera_time);
}

template <class T>
void Writer::compound(std::string_view name, const T& value) {
  raw(name, 0, 0, nullptr);  // a marker, so a reader out of step fails at the right name
  members(*this, value);
}

template <class T>
void Reader::compound(std::string_view name, T& value) {
  field(name, 0, 0);
  try {
    members(*this, value);
  } catch (const std::length_error& error) {
    fail(fmt::format("in '{}': {}", name, error.what()));
  }
}

// What a state read back must satisfy before a simulation may step it.
void check_consistent(const Checkpoint& c, const Reader& reader) {
  const std::size_t n = c.gas.size();
  bool same_length = true;
  const auto fits = [&](auto member) {
    const std::size_t size = (c.gas.*member).size();
    return size == n || (is_optional_field(member) && size == 0);
  };
  std::apply([&](auto... member) { ((same_length &= fits(member)), ...); }, particle_fields);
  if (!same_length) reader.fail("the gas particles' arrays differ in length");
  for (std::size_t i = 0; i < n; ++i)
    if (!c.gas.position[i].allFinite() || !c.gas.velocity[i].allFinite() ||
        !(c.gas.mass[i] > 0) || !(c.gas.smoothing_length[i] > 0))
      reader.fail(fmt::format("gas particle {} has a non-finite position or velocity, or a "
                              "mass or smoothing length that is not positive", i));
  if (!std::isfinite(c.stepping.time) || c.threads < 1 || c.frames < 0 || c.drive.output < 0)
    reader.fail("the run's time, thread count, frame count or output index is out of range");
}

}  // namespace

std::filesystem::path checkpoint_path(const std::filesystem::path& run_folder) {
  return run_folder / "checkpoint" / "checkpoint.sphlab";
}

std::string sealed_checkpoint(std::string_view payload) {
  std::string bytes(magic);
  const std::uint64_t length = payload.size();
  bytes.append(reinterpret_cast<const char*>(&format_version), sizeof format_version);
  bytes.append(reinterpret_cast<const char*>(&byte_order_mark), sizeof byte_order_mark);
  bytes.append(reinterpret_cast<const char*>(&length), sizeof length);
  bytes.append(payload);
  const std::uint64_t checksum = fnv1a(bytes);
  bytes.append(reinterpret_cast<const char*>(&checksum), sizeof checksum);
  return bytes;
}

std::uintmax_t write_checkpoint(const std::filesystem::path& file, const Checkpoint& checkpoint) {
  Writer payload;
  members(payload, checkpoint);
  const std::string bytes = sealed_checkpoint(payload.bytes());
  std::error_code ignored;
  std::filesystem::create_directories(file.parent_path(), ignored);
  write_file_atomically(file, bytes);
  return bytes.size();
}

Checkpoint read_checkpoint(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw CheckpointError(fmt::format("{}: cannot open the checkpoint", file.string()));
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const Reader whole(bytes, file);
  constexpr std::size_t header = magic.size() + 2 * sizeof(std::uint32_t) + sizeof(std::uint64_t);
  if (bytes.size() < magic.size() || std::string_view(bytes).substr(0, magic.size()) != magic)
    whole.fail("it does not start as a sphlab checkpoint does");
  if (bytes.size() < header + sizeof(std::uint64_t)) whole.fail("the file is cut short");
  std::uint32_t version = 0, order = 0;
  std::uint64_t length = 0, checksum = 0;
  std::memcpy(&version, bytes.data() + magic.size(), sizeof version);
  std::memcpy(&order, bytes.data() + magic.size() + 4, sizeof order);
  std::memcpy(&length, bytes.data() + magic.size() + 8, sizeof length);
  if (order != byte_order_mark) whole.fail("written on a machine of the other byte order");
  if (version != format_version)
    whole.fail(fmt::format("format version {}, this build reads version {}", version,
                           format_version));
  if (length != bytes.size() - header - sizeof checksum)
    whole.fail(fmt::format("{} bytes of state announced, {} present (cut short or appended to)",
                           length, bytes.size() - header - sizeof(checksum)));
  std::memcpy(&checksum, bytes.data() + header + length, sizeof checksum);
  if (checksum != fnv1a(std::string_view(bytes).substr(0, header + length)))
    whole.fail("its checksum does not match (the file is damaged)");

  Checkpoint checkpoint;
  Reader reader(std::string_view(bytes).substr(header, length), file);
  try {
    members(reader, checkpoint);
  } catch (const std::length_error& error) {
    reader.fail(error.what());
  }
  if (!reader.done()) reader.fail("bytes left over after the last field");
  check_consistent(checkpoint, reader);
  return checkpoint;
}

}  // namespace sphlab::io
