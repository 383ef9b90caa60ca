// Fuzz target: the transfer-function text format.
#include <cstdint>
#include <string_view>

#include "pbvr/error.hpp"
#include "pbvr/transfer_function.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const pbvr::TransferFunction tf = pbvr::TransferFunction::parse(
        std::string_view(reinterpret_cast<const char*>(data), size), "<fuzz>");
    tf.evaluate(0.5f * (tf.rangeMin() + tf.rangeMax()));
  } catch (const pbvr::Error&) {
  }
  return 0;
}
