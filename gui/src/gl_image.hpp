// pbvr-view: the texture the finished frame is drawn from. Host frames are
// uploaded with glTexSubImage2D; in CUDA builds, frames the CUDA backend left
// in GPU memory go through a pixel buffer object registered with CUDA
// (cuda_gl_image.cpp), without a host copy.
#pragma once

#include <cstdint>

#include "render_worker.hpp"

namespace pbvr::gui {

class GlImage {
 public:
  GlImage();
  ~GlImage();
  GlImage(const GlImage&) = delete;
  GlImage& operator=(const GlImage&) = delete;

  /// RGBA8 rows, row 0 at the top (needs a current GL context).
  void upload(const FinishedFrame& frame);
  /// Float RGBA from the pixel unpack buffer currently bound (CUDA interop).
  void uploadFromBoundPbo(int width, int height);

  unsigned texture() const { return texture_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  void resize(int width, int height, bool floatPixels);

  unsigned texture_ = 0;
  int width_ = 0, height_ = 0;
  bool floatPixels_ = false;
};

}  // namespace pbvr::gui
