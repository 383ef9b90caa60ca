// pbvr-rfa's renderer: an in-situ context (pbvr/insitu.hpp) that reads the
// run's mesh and fields where the solver keeps them, and writes one PNG per
// field and frame (on a thread of its own: PngWriter).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pbvr/insitu.hpp"
#include "png_writer.hpp"
#include "rfa/mesh.hpp"
#include "treatment.hpp"

namespace rfa::app {

/// The fields pbvr-rfa can show, by their option names.
inline const std::vector<std::string>& viewableFields() {
  static const std::vector<std::string> names{"death", "temperature"};
  return names;
}

struct ViewSettings {
  pbvr::BackendKind backend = pbvr::BackendKind::Auto;
  int width = 800;
  int height = 600;
  /// Share of the wall time the renderer may take (0: no budget).
  double gpuShare = 0.0;
  std::vector<std::string> fields = viewableFields();
};

struct FrameReport {
  double renderMs = 0.0;  // the frames' time (GPU time on CUDA), all fields
  double pngMs = 0.0;     // handing the PNGs to the writer (a copy; a wait when it lags)
  std::int64_t bytesUploaded = 0, bytesConverted = 0;
};

class InSituView {
 public:
  /// Shares the run's mesh (in its memory) and the fields shown with pbvr.
  /// With a time budget, each field's frames get an equal part of it.
  InSituView(const Mesh& mesh, TreatmentRun& run, const ViewSettings& settings);
  /// Renders each field of `settings.fields` from `fields` (the run's
  /// renderFields()) to DIR/FIELD_NNNN.png, queued for the PNG thread.
  /// Throws the first failure of an earlier PNG.
  FrameReport render(const RenderFields& fields, const std::string& directory, int frame);
  /// Waits for the queued PNGs; throws the first failure.
  void finishPngs() { png_->finish(); }
  /// Milliseconds the PNG thread spent encoding and writing.
  double pngEncodeMs() const { return png_->encodeMs(); }
  /// False when a field's time budget would skip a frame now (its fewest
  /// particles cost more than its share): the caller skips the frame.
  bool frameDue() const;
  std::string backendName() const;

 private:
  ViewSettings settings_;
  // One context a field: each frames one field, so its time budget sees the
  // interval between its own frames (the solver's steps), not the other's.
  std::vector<std::unique_ptr<pbvr::InSituContext>> contexts_;
  std::unique_ptr<PngWriter> png_;  // on a thread of its own on CUDA with a GPU budget
};

}  // namespace rfa::app
