// Keeps VTK's messages off the terminal while a file is read or written.
//
// VTK readers report failures by printing to the process-wide vtkOutputWindow
// and returning an empty or partial output; they do not throw. While a
// MessageCapture is alive, that window is replaced by one that collects the
// messages, so the caller can turn them into one pbvr::FileError.
#pragma once

#include <mutex>
#include <string>
#include <vector>

#include <vtkSmartPointer.h>

class vtkOutputWindow;

namespace pbvr::vtk::detail {

class MessageCapture {
 public:
  MessageCapture();
  ~MessageCapture();
  MessageCapture(const MessageCapture&) = delete;
  MessageCapture& operator=(const MessageCapture&) = delete;

  /// Error messages so far, each reduced to its text (VTK's "ERROR: In FILE,
  /// line N / vtkClass (0x...): " prefix removed).
  const std::vector<std::string>& errors() const;
  /// The first error, or `fallback` when there is none.
  std::string firstError(const std::string& fallback) const;

 private:
  // One capture at a time: the output window is global.
  std::unique_lock<std::mutex> lock_;
  vtkSmartPointer<vtkOutputWindow> previous_;
  vtkSmartPointer<vtkOutputWindow> window_;
};

}  // namespace pbvr::vtk::detail
