#include "pbvr/progressive.hpp"

#include <string>
#include <vector>

#include "allocation_failure.hpp"
#include "huge_pages.hpp"

namespace pbvr {

ProgressiveRenderer::ProgressiveRenderer(BackendKind kind) : renderer_(kind) {}

void ProgressiveRenderer::reset() {
  frames_ = 0;
}

bool ProgressiveRenderer::sameInputs(const Scene& scene, const TransferFunction& tf,
                                     const Camera& camera, const RenderSettings& settings) const {
  RenderSettings comparable = settings;
  comparable.seed = settings_.seed;
  comparable.threads = settings_.threads;
  return frames_ > 0 && scene.id() == sceneId_ && tf.rangeMin() == tfMin_ &&
         tf.rangeMax() == tfMax_ && tf.table() == tfTable_ && camera == camera_ &&
         comparable == settings_;
}

const Image& ProgressiveRenderer::renderNext(const Scene& scene, const TransferFunction& tf,
                                             const Camera& camera, const RenderSettings& settings) {
  const bool restart = !sameInputs(scene, tf, camera, settings);
  RenderSettings frameSettings = restart ? settings : settings_;
  frameSettings.threads = settings.threads;
  frameSettings.seed = (restart ? settings.seed : settings_.seed) +
                       static_cast<std::uint64_t>(restart ? 0 : frames_);
  // Render first: if it throws, the run so far stays as it was.
  renderer_.render(scene, tf, camera, frameSettings, frame_);

  const std::size_t pixels = frame_.image.pixels.size();
  if (restart) {
    // Room for the new run first: when it cannot be had, the run so far stays
    // as it was. No zero fill: the first frame's loop writes every sum.
    if (4 * pixels > sum_.capacity() || pixels > average_.pixels.capacity()) {
      detail::convertAllocationFailure(
          "the running mean of the " + std::to_string(frame_.image.width) + "x" +
              std::to_string(frame_.image.height) + " image (" +
              std::to_string((pixels * (4 * sizeof(double) + sizeof(Rgba))) >> 20) + " MiB)",
          [&] {
            std::vector<double> sum;
            std::vector<Rgba> average;
            detail::resizeRewritten(sum, 4 * pixels);
            detail::resizeRewritten(average, pixels);
            sum_.swap(sum);
            average_.pixels.swap(average);
          });
    }
    frames_ = 0;
    detail::resizeRewritten(sum_, 4 * pixels);
    average_.width = frame_.image.width;
    average_.height = frame_.image.height;
    detail::resizeRewritten(average_.pixels, pixels);
    sceneId_ = scene.id();
    tfTable_ = tf.table();
    tfMin_ = tf.rangeMin();
    tfMax_ = tf.rangeMax();
    camera_ = camera;
    settings_ = settings;
  }
  ++frames_;
  const bool first = frames_ == 1;
  const double inverse = 1.0 / frames_;
  for (std::size_t i = 0; i < pixels; ++i) {
    const Rgba& p = frame_.image.pixels[i];
    double* s = &sum_[4 * i];
    const double value[4] = {p.r, p.g, p.b, p.a};
    // 0.0 + v, not v: what adding to a zeroed sum gives (+0 for -0).
    for (int k = 0; k < 4; ++k) s[k] = (first ? 0.0 : s[k]) + value[k];
    average_.pixels[i] = {static_cast<float>(s[0] * inverse), static_cast<float>(s[1] * inverse),
                          static_cast<float>(s[2] * inverse), static_cast<float>(s[3] * inverse)};
  }
  return average_;
}

}  // namespace pbvr
