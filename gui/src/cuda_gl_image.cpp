// pbvr-view, CUDA builds: the PBO path (see cuda_gl_image.hpp).
#include "cuda_gl_image.hpp"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <cuda_gl_interop.h>
#include <cuda_runtime.h>

#include <string>

#include "pbvr/error.hpp"

namespace pbvr::gui {
namespace {

void check(cudaError_t status, const char* what) {
  if (status != cudaSuccess)
    throw CudaError(std::string("pbvr-view: ") + what + ": " + cudaGetErrorString(status));
}

}  // namespace

CudaGlImage::~CudaGlImage() {
  // Errors are ignored here: the context may already be gone at exit.
  if (resource_) cudaGraphicsUnregisterResource(static_cast<cudaGraphicsResource_t>(resource_));
  if (pbo_) glDeleteBuffers(1, &pbo_);
  if (staging_) cudaFree(staging_);
}

void CudaGlImage::stage(const Rgba* devicePixels, int width, int height) {
  std::lock_guard lock(mutex_);
  const std::size_t bytes = static_cast<std::size_t>(width) * height * sizeof(Rgba);
  if (width != width_ || height != height_) {
    if (staging_) check(cudaFree(staging_), "cudaFree");
    staging_ = nullptr;
    check(cudaMalloc(&staging_, bytes), "cudaMalloc of the staging image");
    width_ = width;
    height_ = height;
  }
  check(cudaMemcpy(staging_, devicePixels, bytes, cudaMemcpyDeviceToDevice),
        "copying the frame to the staging image");
  fresh_ = true;
}

bool CudaGlImage::present(GlImage& image) {
  std::lock_guard lock(mutex_);
  if (!fresh_) return false;
  const std::size_t bytes = static_cast<std::size_t>(width_) * height_ * sizeof(Rgba);
  if (width_ != pboWidth_ || height_ != pboHeight_) {
    if (resource_)
      check(cudaGraphicsUnregisterResource(static_cast<cudaGraphicsResource_t>(resource_)),
            "cudaGraphicsUnregisterResource");
    resource_ = nullptr;
    if (!pbo_) glGenBuffers(1, &pbo_);
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, pbo_);
    glBufferData(GL_PIXEL_UNPACK_BUFFER, static_cast<GLsizeiptr>(bytes), nullptr, GL_STREAM_DRAW);
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
    cudaGraphicsResource_t resource = nullptr;
    check(cudaGraphicsGLRegisterBuffer(&resource, pbo_, cudaGraphicsRegisterFlagsWriteDiscard),
          "cudaGraphicsGLRegisterBuffer");
    resource_ = resource;
    pboWidth_ = width_;
    pboHeight_ = height_;
  }
  auto resource = static_cast<cudaGraphicsResource_t>(resource_);
  check(cudaGraphicsMapResources(1, &resource), "cudaGraphicsMapResources");
  void* mapped = nullptr;
  std::size_t mappedBytes = 0;
  check(cudaGraphicsResourceGetMappedPointer(&mapped, &mappedBytes, resource),
        "cudaGraphicsResourceGetMappedPointer");
  const cudaError_t copied = cudaMemcpy(mapped, staging_, bytes, cudaMemcpyDeviceToDevice);
  check(cudaGraphicsUnmapResources(1, &resource), "cudaGraphicsUnmapResources");
  check(copied, "copying the frame into the pixel buffer");
  glBindBuffer(GL_PIXEL_UNPACK_BUFFER, pbo_);
  image.uploadFromBoundPbo(width_, height_);
  glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
  fresh_ = false;
  return true;
}

}  // namespace pbvr::gui
