#include "vtk_messages.hpp"

#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>

namespace pbvr::vtk::detail {
namespace {

std::mutex& captureMutex() {
  static std::mutex mutex;
  return mutex;
}

// VTK formats an error as "ERROR: In /path/File.cxx, line 123\nvtkReader
// (0x55d0): what went wrong\n\n": the last part is the message for users.
std::string messageText(const char* text) {
  std::string message = text != nullptr ? text : "";
  if (const std::size_t object = message.find("): "); object != std::string::npos)
    message.erase(0, object + 3);
  while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
  return message;
}

class CollectingWindow : public vtkOutputWindow {
 public:
  static CollectingWindow* New();
  vtkTypeMacro(CollectingWindow, vtkOutputWindow)

      void DisplayText(const char*) override {}
  void DisplayErrorText(const char* text) override { errors.push_back(messageText(text)); }
  void DisplayWarningText(const char*) override {}
  void DisplayGenericWarningText(const char*) override {}
  void DisplayDebugText(const char*) override {}

  std::vector<std::string> errors;
};
vtkStandardNewMacro(CollectingWindow);

}  // namespace

MessageCapture::MessageCapture()
    : lock_(captureMutex()),
      previous_(vtkOutputWindow::GetInstance()),
      window_(vtkSmartPointer<CollectingWindow>::New()) {
  vtkOutputWindow::SetInstance(window_);
}

MessageCapture::~MessageCapture() {
  vtkOutputWindow::SetInstance(previous_);
}

const std::vector<std::string>& MessageCapture::errors() const {
  return static_cast<CollectingWindow*>(window_.Get())->errors;
}

std::string MessageCapture::firstError(const std::string& fallback) const {
  const std::vector<std::string>& all = errors();
  return all.empty() ? fallback : all.front();
}

}  // namespace pbvr::vtk::detail
