#pragma once

// A thin layer over HDF5's C API for the snapshot writer and reader: handles that close
// themselves, and every call checked, so that a damaged or foreign file becomes one exception
// naming the file and what was wrong instead of a crash or a page of HDF5's own error stack.
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace sphlab::io {

// A file that is not a readable snapshot, or one that could not be written; what() names the
// file and what was expected.
class SnapshotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace hdf5 {

// Turns off HDF5's printing of its error stack (every failure here is reported as a
// SnapshotError instead). Idempotent.
void silence_errors();

// An HDF5 identifier that is closed with its own close function when it goes out of scope.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer close) : id_(id), close_(close) {}
  ~Handle() { reset(); }
  Handle(Handle&& other) noexcept : id_(other.id_), close_(other.close_) { other.id_ = -1; }
  Handle& operator=(Handle&& other) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void reset();
  // Gives up ownership without closing (for a close whose result must be checked).
  hid_t release() {
    const hid_t id = id_;
    id_ = -1;
    return id;
  }

 private:
  hid_t id_ = -1;
  Closer close_ = nullptr;
};

// The HDF5 types of a value that snapshots hold: how it is in memory, and the little-endian
// type written to the file (so a file is the same whatever machine wrote it).
struct Types {
  hid_t memory, file;
};
template <class T>
Types types_of() {
  static_assert(std::is_arithmetic_v<T>, "snapshots hold numbers");
  if constexpr (std::is_floating_point_v<T>) {
    static_assert(sizeof(T) == 4 || sizeof(T) == 8);
    return sizeof(T) == 8 ? Types{H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE}
                          : Types{H5T_NATIVE_FLOAT, H5T_IEEE_F32LE};
  } else if constexpr (std::is_signed_v<T>) {
    static_assert(sizeof(T) == 4 || sizeof(T) == 8);
    return sizeof(T) == 8 ? Types{H5T_NATIVE_INT64, H5T_STD_I64LE}
                          : Types{H5T_NATIVE_INT32, H5T_STD_I32LE};
  } else {
    static_assert(sizeof(T) == 1 || sizeof(T) == 2 || sizeof(T) == 4 || sizeof(T) == 8);
    if constexpr (sizeof(T) == 1) return {H5T_NATIVE_UINT8, H5T_STD_U8LE};
    if constexpr (sizeof(T) == 2) return {H5T_NATIVE_UINT16, H5T_STD_U16LE};
    if constexpr (sizeof(T) == 4) return {H5T_NATIVE_UINT32, H5T_STD_U32LE};
    return {H5T_NATIVE_UINT64, H5T_STD_U64LE};
  }
}

// Writes one file. Objects are created without modification times, so that equal contents
// give byte-identical files. Every failure throws SnapshotError naming the file.
class Writer {
 public:
  explicit Writer(const std::filesystem::path& file);  // truncates
  ~Writer() = default;

  // Creates a group by its absolute path ("/Header") and returns it.
  hid_t group(std::string_view path);
  void string_attribute(hid_t object, std::string_view name, std::string_view value);
  // A one-dimensional attribute of `values.size()` elements.
  template <class T>
  void attribute(hid_t object, std::string_view name, std::span<const T> values);
  template <class T>
  void attribute(hid_t object, std::string_view name, T value) {
    attribute<T>(object, name, std::span<const T>(&value, 1));
  }
  // A rows x columns dataset (columns 1: one-dimensional), chunked, shuffled and deflated.
  // Returns it so that the caller can attach attributes.
  template <class T>
  hid_t dataset(hid_t group, std::string_view name, std::span<const T> values,
                std::size_t columns = 1);
  // A second name for an existing object of `group` (a hard link: no data is copied).
  void link(hid_t group, std::string_view existing, std::string_view name);
  // Flushes and closes the file; throws if that fails (a full disk shows here).
  void close();

 private:
  hid_t dataset_with_type(hid_t group, std::string_view name, const void* values, std::size_t rows,
                          std::size_t columns, hid_t memory_type, hid_t file_type);
  void attribute_with_type(hid_t object, std::string_view name, const void* values,
                           std::size_t count, hid_t memory_type, hid_t file_type);
  [[noreturn]] void fail(std::string_view what) const;

  std::filesystem::path path_;
  Handle file_;
  Handle group_properties_;
  std::vector<Handle> open_;  // groups and datasets, closed with the file
};

template <class T>
void Writer::attribute(hid_t object, std::string_view name, std::span<const T> values) {
  const Types types = types_of<T>();
  attribute_with_type(object, name, values.data(), values.size(), types.memory, types.file);
}

template <class T>
hid_t Writer::dataset(hid_t group, std::string_view name, std::span<const T> values,
                      std::size_t columns) {
  const Types types = types_of<T>();
  return dataset_with_type(group, name, values.data(), values.size() / columns, columns,
                           types.memory, types.file);
}

// Reads one file, checking as it goes: a missing object, a wrong type or shape, or data that
// does not decode throws SnapshotError naming the file and the object.
class Reader {
 public:
  // `expected` names what the file should be in the messages ("a sphlab snapshot").
  explicit Reader(const std::filesystem::path& file, std::string expected = "a sphlab snapshot");

  bool has(std::string_view path) const;  // a group or dataset
  bool has_attribute(std::string_view object, std::string_view name) const;
  std::string string_attribute(std::string_view object, std::string_view name) const;
  // An attribute of exactly `count` elements (any numeric type HDF5 converts to T).
  template <class T>
  std::vector<T> attribute(std::string_view object, std::string_view name,
                           std::size_t count) const;
  template <class T>
  T scalar_attribute(std::string_view object, std::string_view name) const {
    return attribute<T>(object, name, 1)[0];
  }
  // Every attribute of a group, by name: strings, single numbers, and arrays of numbers as
  // text (for the scheme descriptions, which are read back but not interpreted).
  std::vector<std::pair<std::string, std::variant<double, std::string>>> attributes(
      std::string_view object) const;
  // A dataset of `rows` x `columns` elements (columns 1: one-dimensional).
  template <class T>
  std::vector<T> dataset(std::string_view path, std::size_t rows, std::size_t columns = 1) const;

  [[noreturn]] void fail(std::string_view what) const;

 private:
  Handle open_attribute(std::string_view object, std::string_view name) const;
  void read_attribute(std::string_view object, std::string_view name, void* values,
                      std::size_t count, hid_t memory_type) const;
  // The dataset at `path`, checked to be numbers of `rows` x `columns` that the file's bytes
  // can hold, before anything is allocated for it: a damaged count or chunk size would
  // otherwise ask for gigabytes.
  Handle open_dataset(std::string_view path, std::size_t rows, std::size_t columns) const;
  void read_dataset(const Handle& dataset, std::string_view path, void* values,
                    hid_t memory_type) const;

  std::filesystem::path path_;
  std::string expected_;
  Handle file_;
};

template <class T>
std::vector<T> Reader::attribute(std::string_view object, std::string_view name,
                                 std::size_t count) const {
  std::vector<T> values(count);
  read_attribute(object, name, values.data(), count, types_of<T>().memory);
  return values;
}

template <class T>
std::vector<T> Reader::dataset(std::string_view path, std::size_t rows, std::size_t columns) const {
  const Handle checked = open_dataset(path, rows, columns);
  std::vector<T> values(rows * columns);
  if (!values.empty()) read_dataset(checked, path, values.data(), types_of<T>().memory);
  return values;
}

}  // namespace hdf5
}  // namespace sphlab::io
