// The loaders that take a path (glTF, vehicle definitions): each fuzz input is written to a file in the
// temporary folder first, named per process so parallel fuzzers do not share it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace cw::fuzz {

inline std::string input_file(const std::uint8_t* data, std::size_t size, const char* extension) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("cw_fuzz_" + std::to_string(::getpid()) + extension))
                               .string();
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

}  // namespace cw::fuzz
