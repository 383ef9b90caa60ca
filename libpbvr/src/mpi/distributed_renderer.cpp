// pbvr: a frame over ranks: the whole mesh's totals, each rank's keys,
// compositing, and each rank's own pixels.
#include <algorithm>
#include <chrono>
#include <exception>
#include <memory>
#include <string>

#include "compositors.hpp"
#include "domain_reduction.hpp"
#include "key_rects.hpp"
#include "mpi_call.hpp"
#include "pbvr/mpi.hpp"

namespace pbvr::mpi {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

constexpr int kGatherTag = 2;

/// Runs `step` and returns its error message ("" when it succeeded): a local
/// failure must not leave the other ranks waiting in the next collective.
template <typename Step>
std::string attempt(Step&& step) {
  try {
    step();
  } catch (const std::exception& error) {
    return error.what()[0] != '\0' ? error.what() : "an unnamed error";
  }
  return {};
}

/// Collective: throws on every rank when `failure` is set on any; returns
/// the maximum over ranks of `value` otherwise (one reduction for both).
std::int64_t agree(MPI_Comm comm, const std::string& failure, std::int64_t value) {
  const std::int64_t mine[2] = {failure.empty() ? 0 : 1, value};
  std::int64_t all[2] = {0, 0};
  detail::check(MPI_Allreduce(mine, all, 2, MPI_INT64_T, MPI_MAX, comm), "MPI_Allreduce");
  if (!failure.empty()) throw MpiError(failure);
  if (all[0] != 0) throw MpiError("the frame failed on another rank");
  return all[1];
}

/// Pixels [dx, dx + width) x [dy, dy + height) of `image`.
void crop(const Image& image, int dx, int dy, int width, int height, Image& out) {
  out.width = width;
  out.height = height;
  out.pixels.resize(static_cast<std::size_t>(width) * height);
  for (int y = 0; y < height; ++y)
    std::copy_n(image.pixels.begin() + static_cast<std::ptrdiff_t>(y + dy) * image.width + dx,
                width, out.pixels.begin() + static_cast<std::ptrdiff_t>(y) * width);
}

/// Collective: unless `kind` is Cpu, makes device (rank on this node) %
/// (devices) current, so that the ranks of a node spread over its GPUs.
BackendKind onNodeLocalDevice(MPI_Comm comm, BackendKind kind) {
  if (kind == BackendKind::Cpu) return kind;
  MPI_Comm node = MPI_COMM_NULL;
  detail::check(MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node),
                "MPI_Comm_split_type");
  int local = 0;
  const int result = MPI_Comm_rank(node, &local);
  MPI_Comm_free(&node);
  detail::check(result, "MPI_Comm_rank");
  const int devices = cudaDeviceCount();
  if (devices > 0) useCudaDevice(local % devices);
  return kind;
}

}  // namespace

DistributedRenderer::DistributedRenderer(MPI_Comm comm, BackendKind kind)
    : renderer_(onNodeLocalDevice(comm, kind)),
      buffers_(std::make_unique<detail::CompositeBuffers>()),
      chunk_(detail::kMaxChunk) {
  detail::check(MPI_Comm_dup(comm, &comm_), "MPI_Comm_dup");
  // Errors come back as codes (then MpiError), not MPI's default abort.
  detail::check(MPI_Comm_set_errhandler(comm_, MPI_ERRORS_RETURN), "MPI_Comm_set_errhandler");
  detail::check(MPI_Comm_rank(comm_, &rank_), "MPI_Comm_rank");
  detail::check(MPI_Comm_size(comm_, &size_), "MPI_Comm_size");
}

DistributedRenderer::~DistributedRenderer() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (comm_ != MPI_COMM_NULL && finalized == 0) MPI_Comm_free(&comm_);
}

void DistributedRenderer::setMaxMessageElements(std::uint64_t elements) {
  if (elements < 1 || elements > detail::kMaxChunk)
    throw InvalidArgumentError("at most 1 to 2^30 elements a message, not " +
                               std::to_string(elements));
  chunk_ = elements;
}

void DistributedRenderer::frame(const Scene& scene, const TransferFunction& tf,
                                const Camera& camera, const RenderSettings& settings,
                                const DisplayLayout& layout, Compositing compositing,
                                CompositeStats& stats) {
  layout.validate(size_);
  if (layout.width != settings.width || layout.height != settings.height)
    throw InvalidArgumentError("the layout is for a " + std::to_string(layout.width) + "x" +
                               std::to_string(layout.height) + " image, the settings render " +
                               std::to_string(settings.width) + "x" +
                               std::to_string(settings.height));
  // The Gaussian reads a pixel's neighbours: each owner superimposes a
  // one-pixel margin too, which overlaps its neighbours' regions.
  const int margin = settings.gaussian ? 1 : 0;
  if (settings.gaussian && (compositing == Compositing::Dense || compositing == Compositing::IceT))
    throw InvalidArgumentError(std::string(compositingName(compositing)) +
                               " compositing needs disjoint regions, and the Gaussian's margins "
                               "overlap: use sparse or auto compositing with the Gaussian");
  if (compositing == Compositing::IceT && !haveIceT())
    throw InvalidArgumentError(
        "this build has no IceT: install paraview-dev and rebuild, or use another compositing");

  auto start = Clock::now();
  DomainTotals domain;
  domain.totalVolume = detail::reduceVolume(comm_, size_, scene.volumeSum());
  if (settings.density == DensityModel::OpacityCorrect) {
    CandidateSum local;
    const std::string failure =
        attempt([&] { local = renderer_.expectedCandidates(scene, tf, camera, settings, domain); });
    agree(comm_, failure, 0);
    domain.expectedCandidates = detail::reduceCandidates(comm_, size_, local);
  }
  stats.reduceMs += msSince(start);

  start = Clock::now();
  const std::string failure =
      attempt([&] { renderer_.renderKeys(scene, tf, camera, settings, domain, keys_); });
  stats.keysMs += msSince(start);
  stats.frame = keys_.stats;

  start = Clock::now();
  const auto touched =
      static_cast<std::int64_t>(std::count(keys_.touched.begin(), keys_.touched.end(), 1));
  stats.tilesTouched += static_cast<std::uint64_t>(touched);
  const std::int64_t mostTouched = agree(comm_, failure, touched);
  stats.reduceMs += msSince(start);
  // Sparse sends at most what dense does but pays per tile (headers,
  // clipping, a message per pair of ranks); measured, it beat dense with up
  // to 57% of the tiles touched on a rank (docs/mpi.md), so dense only when
  // some rank touched nearly all of them.
  Compositing used = compositing;
  if (used == Compositing::Auto)
    used =
        settings.gaussian || 10 * mostTouched < 9 * static_cast<std::int64_t>(keys_.touched.size())
            ? Compositing::Sparse
            : Compositing::Dense;
  stats.used = used;

  start = Clock::now();
  std::vector<detail::SubpixelRect> rects;
  for (const PixelRect& region : layout.regions)
    rects.push_back(
        detail::keyRect(region, margin, settings.width, settings.height, settings.subpixelLevel));
  switch (used) {
    case Compositing::Dense:
      stats.keysSent +=
          detail::compositeDense(comm_, rank_, keys_, rects, chunk_, *buffers_, ownKeys_);
      break;
    case Compositing::BinarySwap:
      stats.keysSent +=
          detail::compositeBinarySwap(comm_, rank_, keys_, rects, chunk_, *buffers_, ownKeys_);
      break;
    case Compositing::IceT:
#if PBVR_HAVE_ICET
      stats.keysSent += detail::compositeIceT(comm_, rank_, keys_, rects, *buffers_, ownKeys_);
#endif
      break;
    case Compositing::RadixK:
      stats.keysSent += detail::compositeRadixK(comm_, rank_, keys_, rects, detail::kRadixK, chunk_,
                                                *buffers_, ownKeys_);
      break;
    default:
      stats.keysSent +=
          detail::compositeSparse(comm_, rank_, keys_, rects, chunk_, *buffers_, ownKeys_);
      break;
  }
  stats.compositeMs += msSince(start);

  start = Clock::now();
  const PixelRect& region = layout.regions[static_cast<std::size_t>(rank_)];
  const detail::SubpixelRect& own = rects[static_cast<std::size_t>(rank_)];
  if (own.empty()) {
    image_ = Image();
  } else {
    const int level = settings.subpixelLevel;
    const PixelRect withMargin{static_cast<int>(own.x0 / level), static_cast<int>(own.y0 / level),
                               static_cast<int>(own.width() / level),
                               static_cast<int>(own.height() / level)};
    renderer_.superimposeKeys(ownKeys_, withMargin, scene, tf, camera, settings, marginImage_);
    crop(marginImage_, region.x - withMargin.x, region.y - withMargin.y, region.width,
         region.height, image_);
  }
  stats.superimposeMs += msSince(start);
}

bool haveIceT() {
  return PBVR_HAVE_ICET != 0;
}

const Image& DistributedRenderer::render(const Scene& scene, const TransferFunction& tf,
                                         const Camera& camera, const RenderSettings& settings,
                                         const DisplayLayout& layout, Compositing compositing) {
  stats_ = CompositeStats{};
  frame(scene, tf, camera, settings, layout, compositing, stats_);
  return image_;
}

Image DistributedRenderer::gather(const Image& own, const DisplayLayout& layout, int root) {
  layout.validate(size_);
  if (root < 0 || root >= size_)
    throw InvalidArgumentError("gather's root " + std::to_string(root) + " is not a rank");
  const PixelRect& mine = layout.regions[static_cast<std::size_t>(rank_)];
  const auto pixels = [](const PixelRect& r) {
    return r.width > 0 && r.height > 0 ? static_cast<std::uint64_t>(r.width) * r.height : 0;
  };
  if (own.pixels.size() != pixels(mine))
    throw InvalidArgumentError("the image to gather is not this rank's region");
  std::vector<MPI_Request> requests;
  if (rank_ != root) {
    if (pixels(mine) > 0)
      detail::sendChunked(own.pixels.data(), 4 * pixels(mine), MPI_FLOAT, root, kGatherTag, comm_,
                          chunk_, requests);
    detail::waitAll(requests);
    return Image();
  }
  std::vector<Image> parts(static_cast<std::size_t>(size_));
  for (int r = 0; r < size_; ++r) {
    const PixelRect& region = layout.regions[static_cast<std::size_t>(r)];
    if (r == root || pixels(region) == 0) continue;
    parts[static_cast<std::size_t>(r)] = Image(region.width, region.height);
    detail::receiveChunked(parts[static_cast<std::size_t>(r)].pixels.data(), 4 * pixels(region),
                           MPI_FLOAT, r, kGatherTag, comm_, chunk_, requests);
  }
  detail::waitAll(requests);
  Image full(layout.width, layout.height);
  for (int r = 0; r < size_; ++r) {
    const PixelRect& region = layout.regions[static_cast<std::size_t>(r)];
    if (pixels(region) == 0) continue;
    const Image& part = r == root ? own : parts[static_cast<std::size_t>(r)];
    for (int y = 0; y < region.height; ++y)
      std::copy_n(part.pixels.begin() + static_cast<std::ptrdiff_t>(y) * region.width, region.width,
                  full.pixels.begin() + static_cast<std::ptrdiff_t>(region.y + y) * layout.width +
                      region.x);
  }
  return full;
}

}  // namespace pbvr::mpi
