#include "vtk_messages.hpp"

#include <vtkLogger.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>

namespace pbvr::vtk::detail {
namespace {

std::mutex& captureMutex() {
  static std::mutex mutex;
  return mutex;
}

// VTK formats a message as "ERROR: In /path/File.cxx, line 123\nvtkReader
// (0x55d0): what went wrong\n\n" (generic warnings without the object): the
// last part is the message for users.
std::string messageText(const char* text) {
  std::string message = text != nullptr ? text : "";
  const std::size_t lineEnd = message.find('\n');
  if (lineEnd != std::string::npos && message.find(": In ") < lineEnd)
    message.erase(0, lineEnd + 1);
  const std::size_t object = message.find(" (0x");
  if (message.starts_with("vtk") && object != std::string::npos) {
    const std::size_t objectEnd = message.find("): ", object);
    if (objectEnd != std::string::npos) message.erase(0, objectEnd + 3);
  }
  while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
  return message;
}

class CollectingWindow : public vtkOutputWindow {
 public:
  static CollectingWindow* New();
  vtkTypeMacro(CollectingWindow, vtkOutputWindow)

      void DisplayText(const char*) override {}
  void DisplayErrorText(const char* text) override { errors.push_back(messageText(text)); }
  void DisplayWarningText(const char* text) override { warnings.push_back(messageText(text)); }
  void DisplayGenericWarningText(const char* text) override {
    warnings.push_back(messageText(text));
  }
  void DisplayDebugText(const char*) override {}

  std::vector<std::string> errors;
  std::vector<std::string> warnings;
};
vtkStandardNewMacro(CollectingWindow);

}  // namespace

MessageCapture::MessageCapture()
    : lock_(captureMutex()),
      previous_(vtkOutputWindow::GetInstance()),
      window_(vtkSmartPointer<CollectingWindow>::New()),
      // vtkLogger has no getter for the stderr level alone; the cutoff is that
      // level unless a log file or callback is more verbose.
      previousStderrVerbosity_(vtkLogger::GetCurrentVerbosityCutoff()) {
  vtkOutputWindow::SetInstance(window_);
  vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
}

MessageCapture::~MessageCapture() {
  vtkLogger::SetStderrVerbosity(static_cast<vtkLogger::Verbosity>(previousStderrVerbosity_));
  vtkOutputWindow::SetInstance(previous_);
}

const std::vector<std::string>& MessageCapture::errors() const {
  return static_cast<CollectingWindow*>(window_.Get())->errors;
}

const std::vector<std::string>& MessageCapture::warnings() const {
  return static_cast<CollectingWindow*>(window_.Get())->warnings;
}

std::string MessageCapture::firstMessage(const std::string& fallback) const {
  if (!errors().empty()) return errors().front();
  if (!warnings().empty()) return warnings().front();
  return fallback;
}

}  // namespace pbvr::vtk::detail
