#include "render/media.hpp"

#include <dlfcn.h>

#include <mutex>
#include <stdexcept>
#include <string>
#include <system_error>

namespace sphlab::render {

namespace {

// The plugin is built beside the program, so it is looked for in the folder of the program
// that runs (not the current folder, nor the loader's search path, which might find another
// build's).
std::filesystem::path plugin_path() {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) throw std::runtime_error("cannot find the program's own folder to load " +
                                      std::string(media_file) + ": " + error.message());
  return self.parent_path() / media_file;
}

const MediaApi* load() {
  const std::filesystem::path path = plugin_path();
  // Lazy binding, as the program's own libraries are bound: binding all of OSMesa's and libav's
  // functions at once (RTLD_NOW) is a large share of a short run's time. The plugin is linked
  // with every symbol resolved (-z defs), so a missing one means a broken installation. Never
  // closed: its objects live as long as the program.
  void* handle = ::dlopen(path.c_str(), RTLD_LAZY | RTLD_LOCAL);
  if (handle == nullptr)
    throw std::runtime_error("cannot load the renderer: " + std::string(::dlerror()));
  using Entry = const MediaApi* (*)();
  const auto entry = reinterpret_cast<Entry>(::dlsym(handle, media_entry));
  if (entry == nullptr)
    throw std::runtime_error("cannot load the renderer: " + path.string() + " has no " +
                             media_entry + " (not sphlab's renderer)");
  const MediaApi* api = entry();
  if (api == nullptr || api->abi != media_abi || api->layout != media_layout())
    throw std::runtime_error("cannot load the renderer: " + path.string() +
                             " was built from other sources than this program; rebuild both");
  return api;
}

}  // namespace

const MediaApi& media() {
  // A failed load is retried by the next caller, each one told why.
  static std::mutex mutex;
  static const MediaApi* api = nullptr;
  const std::lock_guard lock(mutex);
  if (api == nullptr) api = load();
  return *api;
}

}  // namespace sphlab::render
