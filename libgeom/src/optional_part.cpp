#include "tactile/geom/optional_part.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <mutex>
#include <vector>

#include "tactile/geom/error.hpp"

// Set by CMake: the parts configured on (";"-free list "cad,ros,pcl,freenect"), the
// install folder of the modules, and the library folder name relative to the prefix.
#ifndef TACTILE_PARTS_BUILT
#define TACTILE_PARTS_BUILT ""
#endif
#ifndef TACTILE_PART_INSTALL_DIR
#define TACTILE_PART_INSTALL_DIR ""
#endif
#ifndef TACTILE_INSTALL_LIBDIR
#define TACTILE_INSTALL_LIBDIR "lib"
#endif

namespace tactile::geom {
namespace {

struct LoadedPart {
  const void* table = nullptr;
  std::string error;  // why it could not be loaded (empty when loaded)
};

bool part_built(const std::string& name) {
  const std::string built = std::string(",") + TACTILE_PARTS_BUILT + ",";
  return built.find("," + name + ",") != std::string::npos;
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(c >= 'a' && c <= 'z' ? c - 'a' + 'A' : c);
  return s;
}

// The folder of the binary (program or shared object) this function is linked into.
std::string own_folder() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&own_folder), &info) == 0 || !info.dli_fname) return {};
  std::string file = info.dli_fname;
  if (file.find('/') == std::string::npos) {
    // The main program is reported by the name it was started with: ask the kernel.
    char self[4096];
    const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n <= 0) return {};
    file.assign(self, static_cast<std::size_t>(n));
  }
  return file.substr(0, file.find_last_of('/'));
}

std::vector<std::string> search_folders() {
  std::vector<std::string> folders;
  if (const char* env = std::getenv("TACTILE_PART_PATH")) {
    std::string list = env;
    std::size_t start = 0;
    while (start <= list.size()) {
      const std::size_t end = std::min(list.find(':', start), list.size());
      if (end > start) folders.push_back(list.substr(start, end - start));
      start = end + 1;
    }
  }
  const std::string own = own_folder();
  if (!own.empty()) {
    folders.push_back(own + "/../lib/tactile");
    folders.push_back(own + "/../" + TACTILE_INSTALL_LIBDIR + "/tactile");
    folders.push_back(own + "/tactile");  // a shared object installed in LIBDIR itself
  }
  if (*TACTILE_PART_INSTALL_DIR) folders.push_back(TACTILE_PART_INSTALL_DIR);
  return folders;
}

LoadedPart open_part(const std::string& name) {
  if (!part_built(name)) {
    return {nullptr, "is not in this build (configure with -DTACTILE_WITH_" + upper(name) + "=ON)"};
  }
  const std::string file = "libtactile_part_" + name + ".so";
  std::string last_error = "module " + file + " not found";
  for (const std::string& folder : search_folders()) {
    const std::string path = folder + "/" + file;
    if (access(path.c_str(), R_OK) != 0) continue;
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* why = dlerror();
      last_error = "module " + path + " cannot be loaded: " + (why ? why : "unknown error");
      continue;
    }
    const std::string symbol = "tactile_part_" + name + "_v1";
    using Entry = const void* (*)();
    auto entry = reinterpret_cast<Entry>(dlsym(handle, symbol.c_str()));
    if (!entry) {
      last_error = "module " + path + " has no entry point " + symbol;
      dlclose(handle);
      continue;
    }
    return {entry(), {}};  // kept open for the life of the process
  }
  return {nullptr, last_error + " (searched $TACTILE_PART_PATH, beside the program, " +
                       TACTILE_PART_INSTALL_DIR + ")"};
}

const LoadedPart& loaded(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, LoadedPart> parts;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = parts.find(name);
  if (it == parts.end()) it = parts.emplace(name, open_part(name)).first;
  return it->second;
}

}  // namespace

const void* load_part(const std::string& name, const std::string& what) {
  const LoadedPart& part = loaded(name);
  if (!part.table) throw InputError(what, "the optional part '" + name + "' " + part.error);
  return part.table;
}

bool part_available(const std::string& name) { return loaded(name).table != nullptr; }

}  // namespace tactile::geom
