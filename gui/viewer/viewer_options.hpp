// pbvr-view: the command line. The mesh, field, TF, density and size options
// are pbvr-render's (same spellings and checks); the rest are the viewer's.
#pragma once

#include <string>

#include "options.hpp"
#include "view_settings.hpp"

namespace pbvr::gui {

struct ViewerOptions {
  /// What pbvr-render's loaders read: meshPath, fieldName, cellData,
  /// transferFunction, maxOpacity, range, backend.
  cli::Options input;
  /// The view to start from: --settings, then the options given.
  tools::ViewSettings view;
  int threads = 0;  // 0: every core but one (left to the UI)
  std::string logPath;
  std::string screenshotDir = ".";
  bool help = false;
};

/// Throws UsageError (exit 2) for a bad command line, FileError for a bad
/// --settings or --tf file.
ViewerOptions parseViewerOptions(int argc, const char* const* argv);
std::string viewerHelpText();

}  // namespace pbvr::gui
