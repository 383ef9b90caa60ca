// Fuzz target: the PFM image reader.
#include <cstdint>

#include "fuzz_input.hpp"
#include "pbvr/error.hpp"
#include "pbvr/image.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    pbvr::readPfm(pbvr::fuzz::asFile(data, size, ".pfm"));
  } catch (const pbvr::Error&) {
  }
  return 0;
}
