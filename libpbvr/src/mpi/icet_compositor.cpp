// pbvr: IceT (ParaView's, Moreland et al.) as a compositing engine, to
// measure pbvr's own compositors against.
//
// The keys become IceT's z-buffer image: the depth a float in [2^-126, 1)
// whose bits are the key's depth bits less the frame's smallest, plus the
// smallest normal float's (so that no depth is a denormal, which a build
// with denormals flushed would compare as 0), and the payload IceT's 32-bit
// RGBA colour, which z-buffer compositing carries untouched. A float's bits
// order like the float, so IceT's nearest depth is the key minimum's, and
// the key comes back bit for bit from the depth and the colour. Where two
// ranks' particles in one subpixel have the same depth bits, the key
// minimum takes the lower payload and IceT the one it met first: the only
// difference, a subpixel's payload between particles at one depth. A frame
// whose depth bits span more than a float in [2^-126, 1) holds (depths from
// about 1e-19 to 1e19 at once) is refused.
#include <IceT.h>
#include <IceTMPI.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <string>

#include "compositors.hpp"
#include "mpi_call.hpp"
#include "pbvr/error.hpp"

namespace pbvr::mpi::detail {

namespace {

constexpr std::uint32_t kSmallestNormal = 0x00800000u;  // 2^-126
constexpr std::uint32_t kOne = 0x3F800000u;             // 1.0f: IceT's background depth

struct IceTSession {
  IceTCommunicator communicator = nullptr;
  IceTContext context = nullptr;
  ~IceTSession() {
    if (context != nullptr) icetDestroyContext(context);
    if (communicator != nullptr) icetDestroyMPICommunicator(communicator);
  }
};

float floatOfBits(std::uint32_t bits) {
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}
std::uint32_t bitsOfFloat(float f) {
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  return bits;
}

void checkIceT(const char* call) {
  const IceTEnum error = icetGetError();
  if (error != ICET_NO_ERROR)
    throw Error(std::string(call) + " failed (IceT error " + std::to_string(error) + ")");
}

}  // namespace

std::uint64_t compositeIceT(MPI_Comm comm, int rank, const KeyFrame& keys,
                            const std::vector<SubpixelRect>& rects, CompositeBuffers& buffers,
                            std::vector<std::uint64_t>& own) {
  const std::int64_t width = keys.widthSub(), height = keys.heightSub();
  for (std::size_t r = 0; r < rects.size(); ++r)
    for (std::size_t s = 0; s < r; ++s)
      if (!intersect(rects[r], rects[s]).empty())
        throw InvalidArgumentError(
            "IceT compositing needs disjoint regions, and the Gaussian's margins overlap: "
            "use sparse or auto compositing with the Gaussian");

  // The frame's depth bits, over every rank: the offset that maps them below 1.0f.
  std::uint32_t lowHigh[2] = {~0u, 0u};  // min, and max as ~max so one MPI_MIN does both
  for (const std::uint64_t key : keys.keys)
    if (key != kEmptySubpixelKey) {
      const auto depth = static_cast<std::uint32_t>(key >> 32);
      lowHigh[0] = std::min(lowHigh[0], depth);
      lowHigh[1] = std::max(lowHigh[1], depth);
    }
  lowHigh[1] = ~lowHigh[1];
  check(MPI_Allreduce(MPI_IN_PLACE, lowHigh, 2, MPI_UINT32_T, MPI_MIN, comm), "MPI_Allreduce");
  const std::uint32_t low = lowHigh[0], high = ~lowHigh[1];
  if (low <= high && high - low >= kOne - kSmallestNormal)
    throw InvalidArgumentError(
        "IceT compositing: the frame's depths span too many binades for IceT's [0, 1) depth "
        "(depths " +
        std::to_string(floatOfBits(low)) + " to " + std::to_string(floatOfBits(high)) +
        "): use another compositing");

  if (!buffers.icet) {
    auto session = std::make_shared<IceTSession>();
    session->communicator = icetCreateMPICommunicator(comm);
    session->context = icetCreateContext(session->communicator);
    buffers.icet = session;
  }
  icetSetContext(static_cast<IceTSession*>(buffers.icet.get())->context);
  icetResetTiles();
  for (std::size_t r = 0; r < rects.size(); ++r)
    if (!rects[r].empty())
      icetAddTile(static_cast<IceTInt>(rects[r].x0), static_cast<IceTInt>(rects[r].y0),
                  static_cast<IceTSizeType>(rects[r].width()),
                  static_cast<IceTSizeType>(rects[r].height()), static_cast<int>(r));
  icetPhysicalRenderSize(static_cast<IceTInt>(width), static_cast<IceTInt>(height));
  icetSetColorFormat(ICET_IMAGE_COLOR_RGBA_UBYTE);
  icetSetDepthFormat(ICET_IMAGE_DEPTH_FLOAT);
  icetCompositeMode(ICET_COMPOSITE_MODE_Z_BUFFER);
  icetStrategy(ICET_STRATEGY_REDUCE);
  icetSingleImageStrategy(ICET_SINGLE_IMAGE_STRATEGY_RADIXK);
  icetDisable(ICET_FLOATING_VIEWPORT);
  icetEnable(ICET_COLLECT_IMAGES);
  icetDisable(ICET_COMPOSITE_ONE_BUFFER);  // the depths come back too: they are the keys' depths
  checkIceT("setting IceT up");

  // The image over the tiles' union (IceT's global viewport), from (0, 0)
  // when the tiles cover the image, as row bands and walls from the top
  // left do; rows in the keys' order.
  IceTInt viewport[4];
  icetGetIntegerv(ICET_GLOBAL_VIEWPORT, viewport);
  const std::int64_t vx = viewport[0], vy = viewport[1], vw = viewport[2], vh = viewport[3];
  std::vector<std::uint32_t>& colour = buffers.icetColour;
  std::vector<float>& depth = buffers.icetDepth;
  colour.resize(static_cast<std::size_t>(vw * vh));
  depth.resize(static_cast<std::size_t>(vw * vh));
  const float background = 1.0f;
  for (std::int64_t y = 0; y < vh; ++y)
    for (std::int64_t x = 0; x < vw; ++x) {
      const std::size_t i = static_cast<std::size_t>(y * vw + x);
      const std::uint64_t key = keys.keys[static_cast<std::size_t>((vy + y) * width + vx + x)];
      if (key == kEmptySubpixelKey) {
        colour[i] = 0;
        depth[i] = background;
      } else {
        colour[i] = static_cast<std::uint32_t>(key);
        depth[i] = floatOfBits(static_cast<std::uint32_t>(key >> 32) - low + kSmallestNormal);
      }
    }
  const IceTDouble identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  const IceTFloat black[4] = {0, 0, 0, 0};
  const IceTImage image =
      icetCompositeImage(colour.data(), depth.data(), nullptr, identity, identity, black);
  checkIceT("icetCompositeImage");

  const SubpixelRect& mine = rects[static_cast<std::size_t>(rank)];
  own.assign(mine.count(), kEmptySubpixelKey);
  if (!mine.empty()) {
    if (icetImageGetWidth(image) != mine.width() || icetImageGetHeight(image) != mine.height())
      throw Error("IceT returned a " + std::to_string(icetImageGetWidth(image)) + "x" +
                  std::to_string(icetImageGetHeight(image)) + " tile for a " +
                  std::to_string(mine.width()) + "x" + std::to_string(mine.height()) + " region");
    const IceTUInt* tileColour = icetImageGetColorcui(image);
    const IceTFloat* tileDepth = icetImageGetDepthcf(image);
    if (tileColour == nullptr || tileDepth == nullptr)
      throw Error("IceT returned a tile without its colours or depths");
    for (std::size_t i = 0; i < own.size(); ++i)
      if (tileDepth[i] < background)
        own[i] = static_cast<std::uint64_t>(bitsOfFloat(tileDepth[i]) - kSmallestNormal + low)
                     << 32 |
                 tileColour[i];
  }
  IceTDouble bytes = 0.0;
  icetGetDoublev(ICET_BYTES_SENT, &bytes);
  // As keys: IceT's pixel (colour and depth) is a key's 8 bytes.
  return static_cast<std::uint64_t>(bytes) / sizeof(std::uint64_t);
}

}  // namespace pbvr::mpi::detail
