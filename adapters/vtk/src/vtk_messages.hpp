// Keeps VTK's messages off the terminal while a file is read or written.
//
// VTK readers report failures by printing them (to the process-wide
// vtkOutputWindow, and through vtkLogger to stderr) and returning an empty or
// partial output; they do not throw. While a MessageCapture is alive, the
// window is replaced by one that collects the messages and vtkLogger writes
// nothing to stderr, so the caller can turn the messages into one
// pbvr::FileError. Other threads' VTK messages are silenced meanwhile too.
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
  /// Warning messages so far (generic ones included), reduced the same way.
  const std::vector<std::string>& warnings() const;
  /// The first error, else the first warning, else `fallback`.
  std::string firstMessage(const std::string& fallback) const;

 private:
  // One capture at a time: the output window is global.
  std::unique_lock<std::mutex> lock_;
  vtkSmartPointer<vtkOutputWindow> previous_;
  vtkSmartPointer<vtkOutputWindow> window_;
  int previousStderrVerbosity_;
};

}  // namespace pbvr::vtk::detail
