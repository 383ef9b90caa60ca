// pbvr: rendering one mesh over MPI ranks (libpbvr/src/mpi, PBVR_WITH_MPI).
//
// Each rank holds a part of the mesh as a subdomain Scene (pbvr::Subdomain:
// global cell ids, the whole mesh's bounds) and renders its subpixel keys
// (Renderer::renderKeys) with the whole mesh's V_grid and, in opacity-correct
// mode, the whole mesh's expected candidates, both reduced exactly here, so
// its cells draw exactly the particles the single-process frame draws for
// them. Compositing takes the minimum of the keys per subpixel over ranks
// (docs/architecture.md, decision 4) and each rank superimposes the pixels it
// owns (DisplayLayout: rows of the image, or the tiles of a display wall):
// the composited image is bit-identical to the single-process image of the
// whole mesh for any number of ranks and any partition. docs/mpi.md.
//
// Every member function is collective over the renderer's communicator:
// every rank calls it, in the same order, with the same settings, camera, TF
// and layout (their own scenes). An error on one rank after the local frame
// (out of memory, say) is reported on every rank, so that none waits in a
// collective for it.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "pbvr/camera.hpp"
#include "pbvr/error.hpp"
#include "pbvr/image.hpp"
#include "pbvr/keys.hpp"
#include "pbvr/mesh.hpp"
#include "pbvr/mesh_partition.hpp"
#include "pbvr/progressive.hpp"
#include "pbvr/render_settings.hpp"
#include "pbvr/renderer.hpp"
#include "pbvr/scene.hpp"
#include "pbvr/transfer_function.hpp"

namespace pbvr::mpi {

namespace detail {
struct CompositeBuffers;
}

/// A failed MPI call (its error string), or a frame that failed on another rank.
class MpiError : public Error {
 public:
  using Error::Error;
};

/// A collective step that failed on another rank (which reports why).
class FailedOnAnotherRank : public MpiError {
 public:
  FailedOnAnotherRank() : MpiError("the call failed on another rank") {}
};

/// Collective: true when `failedHere` is true on any rank of `comm`.
bool failedOnAnyRank(MPI_Comm comm, bool failedHere);

/// Runs `step` on every rank of `comm` and agrees on its failure, so that no
/// rank waits in a later collective for one that gave up: where it threw,
/// its exception is rethrown; on the other ranks FailedOnAnotherRank.
template <typename Step>
void together(MPI_Comm comm, Step&& step) {
  std::exception_ptr failure;
  try {
    step();
  } catch (...) {
    failure = std::current_exception();
  }
  const bool any = failedOnAnyRank(comm, failure != nullptr);
  if (failure) std::rethrow_exception(failure);
  if (any) throw FailedOnAnotherRank();
}

enum class Compositing {
  /// Dense when some rank touched 90% of the tiles or more, sparse otherwise,
  /// the same choice on every rank (from one reduction); sparse with a Gaussian.
  Auto,
  /// MPI_Reduce_scatter_block with MPI_MIN over every key of the frame:
  /// each rank receives the minima of its own pixels. Needs disjoint regions
  /// and no Gaussian (whose margin overlaps the neighbours').
  Dense,
  /// Each rank sends only the keys of the 32x32-subpixel tiles it touched
  /// (KeyFrame::touched), clipped to each owner's region, straight to that
  /// owner (direct send); the owner takes the minima.
  Sparse,
  /// Binary swap over the touched tiles: log2(ranks) rounds in which pairs
  /// of ranks halve the tiles they hold and min-merge the partner's, then
  /// each tile's final keys go straight to its owners. A rank sends at most
  /// its touched tiles a round, to one partner: fewer messages than direct
  /// send where many ranks touch the same tiles.
  BinarySwap,
  /// Radix-k (IceT's default strategy) over the touched tiles: the rank
  /// count factored into rounds of groups of at most 4, each rank keeping
  /// one part of its tiles a round, then direct send to the owners: log_4
  /// rounds of up to 3 messages, and no rank folded away when the count is
  /// not a power of two.
  RadixK,
  /// IceT (ParaView 5.11's, paraview-dev; haveIceT()): the keys as IceT's
  /// z-buffer image (the depth bits as a float below 1, the payload as the
  /// colour) through icetCompositeImage, the reduce strategy with radix-k,
  /// each region a tile its rank displays. Exact but where two ranks'
  /// particles in a subpixel have the same depth (the payload is then
  /// IceT's pick, not the lower one); disjoint regions only (no Gaussian).
  /// For measuring pbvr's own compositors against (docs/mpi.md).
  IceT,
};
/// Whether this build has IceT (Compositing::IceT).
bool haveIceT();
const char* compositingName(Compositing compositing);
/// "auto", "dense", "sparse", "binary-swap", "radix-k", "icet"; InvalidArgumentError otherwise.
Compositing parseCompositing(const std::string& name);

/// Which pixels each rank superimposes: regions[r] for rank r (width 0: none).
struct DisplayLayout {
  int width = 0, height = 0;  // the image
  std::vector<PixelRect> regions;

  /// Rank r owns rows [r * height / ranks, (r + 1) * height / ranks).
  static DisplayLayout rowBands(int width, int height, int ranks);
  /// A display wall of columns x rows tiles, tile (i, j) (column i, row j
  /// from the top) owned by rank j * columns + i; ranks beyond own none.
  /// InvalidArgumentError when there are more tiles than ranks or than pixels.
  static DisplayLayout wallTiles(int width, int height, int columns, int rows, int ranks);
  /// InvalidArgumentError unless there is a region per rank, each inside the
  /// image, and they do not overlap.
  void validate(int ranks) const;
};

struct CompositeStats {
  Compositing used = Compositing::Dense;
  double keysMs = 0.0;         // the local frame (Renderer::renderKeys)
  double reduceMs = 0.0;       // the whole mesh's totals, and the error/strategy agreement
  double compositeMs = 0.0;    // the exchange of keys and their minima
  double superimposeMs = 0.0;  // the own region's pixels
  std::uint64_t keysSent = 0;  // keys (and tile headers) this rank sent to others
  std::uint64_t tilesTouched = 0;
  FrameStats frame;  // the local frame's statistics
};

/// The whole mesh's bounds from each rank's (empty ranks pass an inverted box).
Bounds reduceBounds(MPI_Comm comm, const Bounds& local);
/// The bounds of a view's points.
Bounds pointBounds(const PointsView& points);

/// Collective: `root` cuts its `mesh` into one part per rank
/// (partitionCells) and every rank receives the owners. A failure on the root
/// (METIS absent, say) throws InvalidArgumentError on every rank.
std::vector<int> partitionOnRoot(MPI_Comm comm, const TetMesh& mesh, Partition partition,
                                 int root = 0);

class DistributedRenderer {
 public:
  /// Works on a duplicate of `comm` (its messages never meet the caller's);
  /// collective. `kind`: each rank's backend (pbvr::Renderer); unless it is
  /// Cpu, a rank with CUDA devices renders on device (node-local rank) %
  /// (device count) (useCudaDevice, before its Renderer is made).
  explicit DistributedRenderer(MPI_Comm comm, BackendKind kind = BackendKind::Auto);
  ~DistributedRenderer();
  DistributedRenderer(const DistributedRenderer&) = delete;
  DistributedRenderer& operator=(const DistributedRenderer&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }

  /// One frame: the own region's pixels (layout.regions[rank()]; empty
  /// when it owns none), bit-identical to that crop of the single-process
  /// image. `scene`: this rank's part (a Subdomain scene, or the whole mesh on
  /// one rank).
  const Image& render(const Scene& scene, const TransferFunction& tf, const Camera& camera,
                      const RenderSettings& settings, const DisplayLayout& layout,
                      Compositing compositing = Compositing::Auto);

  /// `frames` frames with seeds settings.seed + k, each composited as keys
  /// and superimposed, averaged per pixel in double: the crop of what
  /// ProgressiveRenderer's mean is after `frames` renderNext calls.
  const Image& renderProgressive(const Scene& scene, const TransferFunction& tf,
                                 const Camera& camera, const RenderSettings& settings,
                                 const DisplayLayout& layout, int frames,
                                 Compositing compositing = Compositing::Auto);

  /// Frames with seeds settings.seed + k until `rule` stops them, as
  /// ProgressiveRenderer::renderUntil: the estimated RMSE is summed over
  /// every rank's pixels and the elapsed time is the slowest rank's, so every
  /// rank stops after the same frame. The mean of n frames has the bits of
  /// ProgressiveRenderer's after n frames; the estimate's sum runs in another
  /// order (by rank), so a run stopped by the target error may, where the
  /// estimate lands within rounding of the target, stop one frame apart from
  /// the single process's (lastStats().frame: the count and the estimate).
  /// InvalidArgumentError for StopRule::adaptive (one process's image only).
  const Image& renderUntil(const Scene& scene, const TransferFunction& tf, const Camera& camera,
                           const RenderSettings& settings, const DisplayLayout& layout,
                           const StopRule& rule, StopReason* reason = nullptr,
                           Compositing compositing = Compositing::Auto);

  /// The regions' images (each rank's `own`) assembled into the whole image
  /// on `root` (other ranks get an empty image).
  Image gather(const Image& own, const DisplayLayout& layout, int root = 0);

  /// The last frame's (renderProgressive: summed over its frames).
  const CompositeStats& lastStats() const { return stats_; }
  MPI_Comm communicator() const { return comm_; }
  Renderer& renderer() { return renderer_; }
  /// At most this many elements per MPI call (default 2^30, far below int's
  /// limit); tests lower it to split messages as a 2^31-key frame would be.
  void setMaxMessageElements(std::uint64_t elements);

 private:
  void frame(const Scene& scene, const TransferFunction& tf, const Camera& camera,
             const RenderSettings& settings, const DisplayLayout& layout, Compositing compositing,
             CompositeStats& stats);

  MPI_Comm comm_ = MPI_COMM_NULL;
  int rank_ = 0, size_ = 1;
  Renderer renderer_;
  KeyFrame keys_;
  std::unique_ptr<detail::CompositeBuffers> buffers_;
  std::vector<std::uint64_t> ownKeys_;  // the own region's (with margin) composited keys
  std::uint64_t chunk_;
  Image image_, marginImage_;
  std::vector<double> sum_, m2_;  // renderUntil's running sums and squared deviations
  CompositeStats stats_;
};

}  // namespace pbvr::mpi
