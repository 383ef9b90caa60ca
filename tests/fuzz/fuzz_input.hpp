// pbvr fuzz targets: the input as a file, for the readers that take paths.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

namespace pbvr::fuzz {

/// Writes `data` to a file of this process (in /dev/shm when it exists) and
/// returns its path; the same path for every input of a run.
inline std::string asFile(const std::uint8_t* data, std::size_t size, const char* suffix) {
  static const std::string folder = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
  const std::string path =
      folder + "/pbvr-fuzz-" + std::to_string(static_cast<long>(getpid())) + suffix;
  if (std::FILE* file = std::fopen(path.c_str(), "wb")) {
    if (size > 0) std::fwrite(data, 1, size, file);
    std::fclose(file);
  }
  return path;
}

}  // namespace pbvr::fuzz
