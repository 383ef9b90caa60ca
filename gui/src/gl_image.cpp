// pbvr-view: texture uploads.
#include "gl_image.hpp"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>

namespace pbvr::gui {

GlImage::GlImage() {
  glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  // One texel per pixel: the image is rendered at the window's size.
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

GlImage::~GlImage() {
  glDeleteTextures(1, &texture_);
}

void GlImage::resize(int width, int height, bool floatPixels) {
  if (width == width_ && height == height_ && floatPixels == floatPixels_) return;
  width_ = width;
  height_ = height;
  floatPixels_ = floatPixels;
  glTexImage2D(GL_TEXTURE_2D, 0, floatPixels ? GL_RGBA32F : GL_RGBA8, width, height, 0, GL_RGBA,
               floatPixels ? GL_FLOAT : GL_UNSIGNED_BYTE, nullptr);
}

void GlImage::upload(const FinishedFrame& frame) {
  if (frame.rgba.empty()) return;
  glBindTexture(GL_TEXTURE_2D, texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  resize(frame.width, frame.height, false);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, frame.width, frame.height, GL_RGBA, GL_UNSIGNED_BYTE,
                  frame.rgba.data());
}

void GlImage::uploadFromBoundPbo(int width, int height) {
  glBindTexture(GL_TEXTURE_2D, texture_);
  resize(width, height, true);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width, height, GL_RGBA, GL_FLOAT, nullptr);
}

}  // namespace pbvr::gui
