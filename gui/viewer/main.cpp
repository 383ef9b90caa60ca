// pbvr-view: the viewer alone, on a mesh file.
#include <algorithm>
#include <iostream>
#include <memory>
#include <thread>

#include "command_line.hpp"
#include "mesh_input.hpp"
#include "render_worker.hpp"
#include "scene_input.hpp"
#include "viewer_app.hpp"
#include "viewer_options.hpp"
#include "viewer_state.hpp"
#include "window.hpp"

namespace {

pbvr::gui::FieldData fieldOf(const pbvr::TetMesh& mesh, const std::string& name) {
  pbvr::gui::FieldData data;
  data.name = name;
  for (const pbvr::TetMesh::Field& field : mesh.fields) {
    if (field.name != name) continue;
    data.values.resize(field.values.size());
    std::transform(field.values.begin(), field.values.end(), data.values.begin(),
                   [](double v) { return static_cast<float>(v); });
  }
  return data;
}

int run(pbvr::gui::ViewerOptions& options) {
  auto mesh = std::make_shared<const pbvr::TetMesh>(pbvr::cli::loadMesh(options.input));
  const std::string field = pbvr::cli::chooseField(options.input, *mesh);
  pbvr::gui::ViewerState state;
  state.view = options.view;
  state.view.field = field;
  for (const pbvr::TetMesh::Field& f : mesh->fields) state.fieldNames.push_back(f.name);

  pbvr::gui::Window window("pbvr-view " + options.input.meshPath, state.view.render.width,
                           state.view.render.height);
  // The UI thread keeps a core while the CPU backend renders.
  const int threads = options.threads > 0
                          ? options.threads
                          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()) - 1);
  pbvr::gui::RenderWorker worker(mesh, options.input.backend, threads, pbvr::gui::wakeUi);
  state.selectField = [&worker, &mesh](const std::string& name) {
    worker.setField(fieldOf(*mesh, name));
  };
  worker.setField(fieldOf(*mesh, field));
  return pbvr::gui::runViewer(window, state, worker, {options.logPath, options.screenshotDir});
}

}  // namespace

int main(int argc, char** argv) {
  return pbvr::tools::runTool("pbvr-view", [&] {
    pbvr::gui::ViewerOptions options = pbvr::gui::parseViewerOptions(argc, argv);
    if (options.help) {
      std::cout << pbvr::gui::viewerHelpText();
      return 0;
    }
    return run(options);
  });
}
