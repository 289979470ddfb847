// Finds and loads the module clearway_libsumo (libsumo_session.cpp) for Link's in-process SUMO.
#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>
#include <vector>

#include "clearway/sumo/session.hpp"

namespace cw::sumo::detail {

namespace {

constexpr const char* kModuleFile = "libclearway_libsumo.so";

// Where the module may be, first match wins: $CLEARWAY_LIBSUMO_MODULE alone when it is set; else beside
// the running program, where this build put it, and where `cmake --install` puts it.
std::vector<std::filesystem::path> candidates() {
  if (const char* env = std::getenv("CLEARWAY_LIBSUMO_MODULE"); env && *env) return {env};
  std::vector<std::filesystem::path> out;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) out.push_back(exe.parent_path() / kModuleFile);
#ifdef CW_LIBSUMO_MODULE_BUILT
  out.emplace_back(CW_LIBSUMO_MODULE_BUILT);
#endif
#ifdef CW_LIBSUMO_MODULE_INSTALLED
  out.emplace_back(CW_LIBSUMO_MODULE_INSTALLED);
#endif
  return out;
}

}  // namespace

Result<std::unique_ptr<Session>> make_libsumo_session() {
  std::string looked;
  for (const std::filesystem::path& p : candidates()) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(p, ec)) {
      looked += (looked.empty() ? "" : ", ") + p.string();
      continue;
    }
    // RTLD_LOCAL: libsumo's symbols stay out of the program's scope (libtraci defines the same TraCI
    // types). Never closed: libsumo keeps its simulation in static state until the process ends.
    void* handle = dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* why = dlerror();
      return Status(Errc::unavailable, "cannot load " + p.string() + ": " + (why ? why : "dlopen failed"));
    }
    const auto entry = reinterpret_cast<LibsumoEntry>(dlsym(handle, kLibsumoEntry));
    if (!entry) {
      return Status(Errc::bad_format, p.string() + ": no " + std::string(kLibsumoEntry) +
                                          " (a module of another Clearway version?)");
    }
    return std::unique_ptr<Session>(entry());
  }
  return Status(Errc::unavailable, "the in-process module " + std::string(kModuleFile) +
                                       " is not there (looked at " + looked +
                                       "); it is built when Debian's libsumocpp is found (package sumo), or "
                                       "use --traffic sumo for a local server");
}

}  // namespace cw::sumo::detail
