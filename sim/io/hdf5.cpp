#include "sim/io/hdf5.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <mutex>

namespace sphlab::io::hdf5 {

void silence_errors() {
  static std::once_flag once;
  std::call_once(once, [] { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); });
}

Handle& Handle::operator=(Handle&& other) noexcept {
  if (this != &other) {
    reset();
    id_ = other.id_;
    close_ = other.close_;
    other.id_ = -1;
  }
  return *this;
}

void Handle::reset() {
  if (id_ >= 0 && close_ != nullptr) close_(id_);
  id_ = -1;
}

namespace {

// A fixed-length string type of `size` bytes, padded with NULs: what GADGET-style readers
// (yt's SWIFT frontend among them) expect of header strings.
Handle fixed_string_type(std::size_t size) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  if (!type.valid() || H5Tset_size(type.get(), std::max<std::size_t>(size, 1)) < 0 ||
      H5Tset_strpad(type.get(), H5T_STR_NULLPAD) < 0)
    return {};
  return type;
}

// Rows per chunk: about 0.75 MB of doubles per chunk of a three-column array, large enough
// that deflate works on whole runs of similar values and small enough for HDF5's chunk cache.
constexpr std::size_t chunk_rows = 32768;
// Particle data in doubles barely compresses (mantissas are noise; the shuffled exponents and
// the integer arrays are what shrink), so the fastest level gives nearly all there is to gain.
constexpr unsigned deflate_level = 1;

}  // namespace

Writer::Writer(const std::filesystem::path& file) : path_(file) {
  silence_errors();
  // Creation properties without modification times: for the root group (through the file's
  // creation properties, which are a group's) and for every group created later.
  Handle file_properties(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
  if (!file_properties.valid() || H5Pset_obj_track_times(file_properties.get(), 0) < 0)
    fail("could not set up the file's creation properties");
  group_properties_ = Handle(H5Pcreate(H5P_GROUP_CREATE), H5Pclose);
  if (!group_properties_.valid() || H5Pset_obj_track_times(group_properties_.get(), 0) < 0)
    fail("could not set up group creation properties");
  // The 1.8 file format, which every HDF5 reader since 2008 opens, is the earliest that can
  // move attributes larger than an object header's 64 KiB (a long scene text) to dense storage.
  Handle access_properties(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (!access_properties.valid() ||
      H5Pset_libver_bounds(access_properties.get(), H5F_LIBVER_V18, H5F_LIBVER_V18) < 0)
    fail("could not set up the file's access properties");
  file_ = Handle(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, file_properties.get(),
                           access_properties.get()),
                 H5Fclose);
  if (!file_.valid()) fail("could not create the file");
}

void Writer::fail(std::string_view what) const {
  throw SnapshotError(fmt::format("{}: {}", path_.string(), what));
}

hid_t Writer::group(std::string_view path) {
  const std::string name(path);
  Handle g(H5Gcreate2(file_.get(), name.c_str(), H5P_DEFAULT, group_properties_.get(), H5P_DEFAULT),
           H5Gclose);
  if (!g.valid()) fail(fmt::format("could not create group {}", name));
  open_.push_back(std::move(g));
  return open_.back().get();
}

void Writer::string_attribute(hid_t object, std::string_view name, std::string_view value) {
  const std::string key(name);
  Handle type = fixed_string_type(value.size());
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  if (!type.valid() || !space.valid()) fail(fmt::format("could not describe attribute {}", key));
  Handle attribute(H5Acreate2(object, key.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose);
  // An empty string is stored as one NUL (HDF5 has no zero-length strings).
  const std::string padded = value.empty() ? std::string(1, '\0') : std::string(value);
  if (!attribute.valid() || H5Awrite(attribute.get(), type.get(), padded.data()) < 0)
    fail(fmt::format("could not write attribute {}", key));
}

void Writer::attribute_with_type(hid_t object, std::string_view name, const void* values,
                                 std::size_t count, hid_t memory_type, hid_t file_type) {
  const std::string key(name);
  const hsize_t dims[1] = {count};
  Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose);
  if (!space.valid()) fail(fmt::format("could not describe attribute {}", key));
  Handle attribute(H5Acreate2(object, key.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose);
  if (!attribute.valid() || H5Awrite(attribute.get(), memory_type, values) < 0)
    fail(fmt::format("could not write attribute {}", key));
}

hid_t Writer::dataset_with_type(hid_t group, std::string_view name, const void* values,
                                std::size_t rows, std::size_t columns, hid_t memory_type,
                                hid_t file_type) {
  const std::string key(name);
  const int rank = columns == 1 ? 1 : 2;
  const std::array<hsize_t, 2> dims{rows, columns};
  Handle space(H5Screate_simple(rank, dims.data(), nullptr), H5Sclose);
  Handle properties(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (!space.valid() || !properties.valid() || H5Pset_obj_track_times(properties.get(), 0) < 0)
    fail(fmt::format("could not describe dataset {}", key));
  // An empty array cannot be chunked (a chunk has at least one element): it stays contiguous.
  if (rows > 0) {
    const std::array<hsize_t, 2> chunk{std::min(rows, chunk_rows), columns};
    // Shuffle groups the bytes of equal significance, so deflate finds the exponents' runs; the
    // Fletcher checksum (as SWIFT's files carry) makes a damaged chunk an error on reading
    // rather than wrong numbers.
    if (H5Pset_chunk(properties.get(), rank, chunk.data()) < 0 ||
        H5Pset_shuffle(properties.get()) < 0 || H5Pset_deflate(properties.get(), deflate_level) < 0 ||
        H5Pset_fletcher32(properties.get()) < 0)
      fail(fmt::format("could not set the compression of dataset {}", key));
  }
  Handle dataset(H5Dcreate2(group, key.c_str(), file_type, space.get(), H5P_DEFAULT,
                            properties.get(), H5P_DEFAULT),
                 H5Dclose);
  if (!dataset.valid()) fail(fmt::format("could not create dataset {}", key));
  if (rows > 0 &&
      H5Dwrite(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values) < 0)
    fail(fmt::format("could not write dataset {}", key));
  open_.push_back(std::move(dataset));
  return open_.back().get();
}

void Writer::link(hid_t group, std::string_view existing, std::string_view name) {
  const std::string from(existing), to(name);
  if (H5Lcreate_hard(group, from.c_str(), group, to.c_str(), H5P_DEFAULT, H5P_DEFAULT) < 0)
    fail(fmt::format("could not link {} to {}", to, from));
}

void Writer::close() {
  if (!file_.valid()) return;
  const bool flushed = H5Fflush(file_.get(), H5F_SCOPE_GLOBAL) >= 0;
  while (!open_.empty()) open_.pop_back();
  const hid_t id = file_.release();
  if (H5Fclose(id) < 0 || !flushed) fail("could not finish writing the file (is the disk full?)");
}

// ---------------------------------------------------------------------------------------------

namespace {

// Splits "/PartType0/Coordinates" into its links, for checking each level exists.
std::vector<std::string> components(std::string_view path) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (start < path.size()) {
    const std::size_t slash = path.find('/', start);
    const std::size_t end = slash == std::string_view::npos ? path.size() : slash;
    if (end > start) parts.emplace_back(path.substr(start, end - start));
    start = end + 1;
  }
  return parts;
}

}  // namespace

Reader::Reader(const std::filesystem::path& file, std::string expected)
    : path_(file), expected_(std::move(expected)) {
  silence_errors();
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) fail("no such file");
  const htri_t signature = H5Fis_hdf5(file.c_str());
  if (signature <= 0) fail(fmt::format("not an HDF5 file (expected {})", expected_));
  file_ = Handle(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file_.valid()) fail("the HDF5 file is truncated or damaged and cannot be opened");
}

void Reader::fail(std::string_view what) const {
  throw SnapshotError(fmt::format("{}: {}", path_.string(), what));
}

bool Reader::has(std::string_view path) const {
  std::string prefix;
  for (const std::string& part : components(path)) {
    prefix += "/" + part;
    if (H5Lexists(file_.get(), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
  }
  return true;
}

bool Reader::has_attribute(std::string_view object, std::string_view name) const {
  if (!has(object)) return false;
  const std::string where(object), key(name);
  return H5Aexists_by_name(file_.get(), where.c_str(), key.c_str(), H5P_DEFAULT) > 0;
}

Handle Reader::open_attribute(std::string_view object, std::string_view name) const {
  if (!has_attribute(object, name))
    fail(fmt::format("{} has no attribute \"{}\" (expected {})", object, name, expected_));
  const std::string where(object), key(name);
  Handle attribute(H5Aopen_by_name(file_.get(), where.c_str(), key.c_str(), H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose);
  if (!attribute.valid()) fail(fmt::format("cannot open attribute {} of {}", name, object));
  return attribute;
}

std::string Reader::string_attribute(std::string_view object, std::string_view name) const {
  const Handle attribute = open_attribute(object, name);
  const Handle type(H5Aget_type(attribute.get()), H5Tclose);
  const Handle space(H5Aget_space(attribute.get()), H5Sclose);
  if (!type.valid() || !space.valid() || H5Tget_class(type.get()) != H5T_STRING ||
      H5Sget_simple_extent_npoints(space.get()) != 1)
    fail(fmt::format("attribute {} of {} is not a string", name, object));
  const htri_t variable = H5Tis_variable_str(type.get());
  if (variable < 0) fail(fmt::format("attribute {} of {} is damaged", name, object));
  if (variable > 0) {
    Handle memory(H5Tcopy(H5T_C_S1), H5Tclose);
    char* text = nullptr;
    if (!memory.valid() || H5Tset_size(memory.get(), H5T_VARIABLE) < 0 ||
        H5Aread(attribute.get(), memory.get(), &text) < 0 || text == nullptr)
      fail(fmt::format("cannot read attribute {} of {}", name, object));
    std::string value(text);
    H5free_memory(text);
    return value;
  }
  const std::size_t size = H5Tget_size(type.get());
  if (size == 0) fail(fmt::format("attribute {} of {} is damaged", name, object));
  Handle memory = fixed_string_type(size);
  std::string value(size, '\0');
  if (!memory.valid() || H5Aread(attribute.get(), memory.get(), value.data()) < 0)
    fail(fmt::format("cannot read attribute {} of {}", name, object));
  value.resize(value.find_last_not_of('\0') + 1);  // npos + 1 == 0: all padding
  return value;
}

void Reader::read_attribute(std::string_view object, std::string_view name, void* values,
                            std::size_t count, hid_t memory_type) const {
  const Handle attribute = open_attribute(object, name);
  const Handle type(H5Aget_type(attribute.get()), H5Tclose);
  const Handle space(H5Aget_space(attribute.get()), H5Sclose);
  const H5T_class_t type_class = type.valid() ? H5Tget_class(type.get()) : H5T_NO_CLASS;
  if (type_class != H5T_INTEGER && type_class != H5T_FLOAT)
    fail(fmt::format("attribute {} of {} is not a number", name, object));
  const hssize_t points = space.valid() ? H5Sget_simple_extent_npoints(space.get()) : -1;
  if (points != static_cast<hssize_t>(count))
    fail(fmt::format("attribute {} of {} has {} values, expected {}", name, object, points, count));
  if (H5Aread(attribute.get(), memory_type, values) < 0)
    fail(fmt::format("cannot read attribute {} of {}", name, object));
}

std::vector<std::pair<std::string, std::variant<double, std::string>>> Reader::attributes(
    std::string_view object) const {
  if (!has(object)) fail(fmt::format("no group {} (expected {})", object, expected_));
  const std::string where(object);
  const Handle group(H5Oopen(file_.get(), where.c_str(), H5P_DEFAULT), H5Oclose);
  if (!group.valid()) fail(fmt::format("cannot open {}", object));
  std::vector<std::string> names;
  // The callback only collects names: nothing that throws runs inside HDF5's iteration.
  const auto collect = [](hid_t, const char* name, const H5A_info_t*, void* out) -> herr_t {
    static_cast<std::vector<std::string>*>(out)->emplace_back(name);
    return 0;
  };
  hsize_t position = 0;
  if (H5Aiterate2(group.get(), H5_INDEX_NAME, H5_ITER_INC, &position, collect, &names) < 0)
    fail(fmt::format("cannot list the attributes of {}", object));
  std::vector<std::pair<std::string, std::variant<double, std::string>>> out;
  for (const std::string& name : names) {
    const Handle handle = open_attribute(object, name);
    const Handle type(H5Aget_type(handle.get()), H5Tclose);
    const H5T_class_t type_class = type.valid() ? H5Tget_class(type.get()) : H5T_NO_CLASS;
    if (type_class == H5T_STRING) {
      out.emplace_back(name, string_attribute(object, name));
    } else if (type_class == H5T_INTEGER || type_class == H5T_FLOAT) {
      const Handle space(H5Aget_space(handle.get()), H5Sclose);
      const hssize_t points = space.valid() ? H5Sget_simple_extent_npoints(space.get()) : -1;
      if (points < 0) fail(fmt::format("attribute {} of {} is damaged", name, object));
      const std::vector<double> values = attribute<double>(object, name, points);
      if (values.size() == 1)
        out.emplace_back(name, values[0]);
      else
        out.emplace_back(name, fmt::format("{}", fmt::join(values, " ")));
    }
  }
  return out;
}

Handle Reader::open_dataset(std::string_view path, std::size_t rows, std::size_t columns) const {
  if (!has(path)) fail(fmt::format("no dataset {} (expected {})", path, expected_));
  const std::string where(path);
  Handle dataset(H5Dopen2(file_.get(), where.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dataset.valid()) fail(fmt::format("{} is not a dataset", path));
  const Handle type(H5Dget_type(dataset.get()), H5Tclose);
  const H5T_class_t type_class = type.valid() ? H5Tget_class(type.get()) : H5T_NO_CLASS;
  if (type_class != H5T_INTEGER && type_class != H5T_FLOAT)
    fail(fmt::format("{} does not hold numbers", path));
  const Handle space(H5Dget_space(dataset.get()), H5Sclose);
  const int rank = space.valid() ? H5Sget_simple_extent_ndims(space.get()) : -1;
  std::array<hsize_t, 2> dims{0, 0};
  const int expected_rank = columns == 1 ? 1 : 2;
  if (rank != expected_rank || H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr) < 0 ||
      dims[0] != rows || (rank == 2 && dims[1] != columns))
    fail(fmt::format("{} has shape {}x{} (rank {}), expected {}x{}", path, dims[0], dims[1], rank,
                     rows, columns));
  // HDF5 takes a chunk's stored size from the file and allocates a buffer of it to read the
  // chunk into: a damaged size (1.7 GB in a 56 kB frame file) costs seconds of zeroing memory
  // before the read fails. What the dataset stores must fit in the file.
  hsize_t file_bytes = 0;
  const hsize_t stored = H5Dget_storage_size(dataset.get());
  if (H5Fget_filesize(file_.get(), &file_bytes) < 0 || stored > file_bytes)
    fail(fmt::format("{} is damaged: it claims {} bytes in a file of {}", path, stored,
                     file_bytes));
  // HDF5 1.10 trusts a chunk's size and filter mask: its Fletcher32 filter takes the checksum
  // from a chunk's last four bytes without checking that the chunk has them (a damaged size of 1
  // made it read far past the chunk's buffer, a segfault in H5_checksum_fletcher32), and a chunk
  // that says its filters were skipped is copied as raw elements whatever its size (a heap
  // overflow in H5VM_memcpyvv). Every chunk must lie inside the file, hold more than the
  // checksum where the dataset has one, and have been through every filter, as the writer's
  // are; an unfiltered chunk must hold its elements whole.
  const Handle layout(H5Dget_create_plist(dataset.get()), H5Pclose);
  if (!layout.valid()) fail(fmt::format("{} is damaged: its layout cannot be read", path));
  if (H5Pget_layout(layout.get()) == H5D_CHUNKED) {
    const bool checksummed = H5Pget_filter_by_id2(layout.get(), H5Z_FILTER_FLETCHER32, nullptr,
                                                  nullptr, nullptr, 0, nullptr, nullptr) >= 0;
    std::array<hsize_t, 2> chunk_dims{1, 1};
    const int filters = H5Pget_nfilters(layout.get());
    if (filters < 0 || H5Pget_chunk(layout.get(), rank, chunk_dims.data()) != rank)
      fail(fmt::format("{} is damaged: its chunking cannot be read", path));
    const hsize_t chunk_bytes = chunk_dims[0] * (rank == 2 ? chunk_dims[1] : 1) *
                                H5Tget_size(type.get());
    hsize_t chunks = 0;
    if (H5Dget_num_chunks(dataset.get(), space.get(), &chunks) < 0)
      fail(fmt::format("{} is damaged: its chunks cannot be listed", path));
    for (hsize_t k = 0; k < chunks; ++k) {
      std::array<hsize_t, 2> offset{0, 0};
      unsigned filter_mask = 0;
      haddr_t address = 0;
      hsize_t size = 0;
      if (H5Dget_chunk_info(dataset.get(), space.get(), k, offset.data(), &filter_mask, &address,
                            &size) < 0 ||
          (checksummed && size <= 4) || filter_mask != 0 ||
          (filters == 0 && size != chunk_bytes) || address > file_bytes ||
          size > file_bytes - address)
        fail(fmt::format("{} is damaged: chunk {} claims {} bytes at {} in a file of {}", path,
                         k, size, address, file_bytes));
    }
  }
  return dataset;
}

void Reader::read_dataset(const Handle& dataset, std::string_view path, void* values,
                          hid_t memory_type) const {
  if (H5Dread(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values) < 0)
    fail(fmt::format("{} cannot be read: the file is damaged", path));
}

}  // namespace sphlab::io::hdf5
