// pbvr-view, CUDA builds: frames the CUDA backend leaves in GPU memory
// (ImageMemory::Device) reach the screen through a pixel buffer object that
// CUDA writes (cudaGraphicsGLRegisterBuffer), with no host copy. The render
// thread copies each frame device to device into a staging buffer (the
// renderer's image is only valid until its next frame); the UI thread copies
// the newest staged frame into the PBO and from there into the texture.
#pragma once

#include <mutex>

#include "gl_image.hpp"
#include "pbvr/color.hpp"

namespace pbvr::gui {

class CudaGlImage {
 public:
  CudaGlImage() = default;
  ~CudaGlImage();
  CudaGlImage(const CudaGlImage&) = delete;
  CudaGlImage& operator=(const CudaGlImage&) = delete;

  /// Render thread (RenderWorker's device sink). Throws CudaError.
  void stage(const Rgba* devicePixels, int width, int height);
  /// UI thread, GL context current: the newest staged frame into `image`;
  /// false when none is new. Throws CudaError.
  bool present(GlImage& image);

 private:
  std::mutex mutex_;
  void* staging_ = nullptr;  // device memory, width_ * height_ RGBA floats
  int width_ = 0, height_ = 0;
  bool fresh_ = false;
  unsigned pbo_ = 0;
  int pboWidth_ = 0, pboHeight_ = 0;
  void* resource_ = nullptr;  // cudaGraphicsResource_t of the PBO
};

}  // namespace pbvr::gui
