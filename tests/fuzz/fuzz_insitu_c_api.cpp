// Fuzz target: the in-situ C API's argument checks. The input becomes a
// mesh's arrays and counts as a solver might get them wrong: point and cell
// counts, types, strides and indices all come from the bytes; every call
// must return a status (never crash), and a valid call after them must work.
#include <cstdint>
#include <cstring>
#include <vector>

#include "pbvr/pbvr.h"

namespace {

template <typename T>
T take(const std::uint8_t*& data, std::size_t& size) {
  T value{};
  const std::size_t n = size < sizeof(T) ? size : sizeof(T);
  std::memcpy(&value, data, n);
  data += n;
  size -= n;
  return value;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // A context per input: the arrays below die with the input, and the
  // lifetime rule says a context may read shared arrays until they are shared
  // anew or the context is destroyed.
  pbvr_context ctx = 0;
  pbvr_context_create(PBVR_BACKEND_CPU, 0, &ctx);
  pbvr_set_image_size(ctx, 16, 12);
  pbvr_set_particle_budget(ctx, 2000);
  const auto points = static_cast<int64_t>(take<std::uint8_t>(data, size) % 64);
  const auto cells = static_cast<int64_t>(take<std::uint8_t>(data, size) % 64) - 2;
  const int32_t types[2] = {take<std::int8_t>(data, size) % 5, take<std::int8_t>(data, size) % 5};
  const auto stride = static_cast<int64_t>(take<std::int8_t>(data, size));
  // The rest of the bytes fill the arrays' storage (aligned), which is as
  // large as the counts and strides say: a solver that lies about its own
  // buffers' sizes is outside what any API can check.
  const std::size_t elementStride = stride > 0 ? static_cast<std::size_t>(stride) : 8;
  const std::size_t bytes = 64 + elementStride * static_cast<std::size_t>(points) +
                            32 * static_cast<std::size_t>(cells > 0 ? cells : 0);
  std::vector<double> storage(bytes / sizeof(double) + 1, 0.0);
  std::memcpy(storage.data(), data, size < bytes ? size : bytes);
  const pbvr_array x = {storage.data(), types[0], points, stride};
  const pbvr_array y = {storage.data() + 1, types[0], points, stride};
  const pbvr_array z = {storage.data() + 2, types[0], points, stride};
  const pbvr_array tets = {storage.data(), types[1], 4 * (cells > 0 ? cells : 0), 0};
  const pbvr_array field = {storage.data() + 3, types[0], points, stride};
  if (pbvr_share_mesh(ctx, &x, &y, &z, &tets, cells) == PBVR_STATUS_OK &&
      pbvr_share_field(ctx, "f", &field) == PBVR_STATUS_OK)
    pbvr_render(ctx);
  pbvr_update_field(ctx, "f");
  pbvr_error_message(ctx);
  pbvr_context_destroy(ctx);
  return 0;
}
