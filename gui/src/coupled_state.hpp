// pbvr-view, coupled mode: what the panel and the solver thread share. The
// solver reads it at each step without taking a lock, except while the user
// has paused it (then it sleeps on the condition variable until resumed or
// given a single step).
#pragma once

#include <atomic>
#include <condition_variable>
#include <mutex>

namespace pbvr::gui {

struct CoupledState {
  std::atomic<bool> paused{false};
  std::atomic<int> stepsGranted{0};  // single steps allowed while paused
  std::atomic<int> renderInterval{1};
  std::atomic<long> step{-1};  // the solver's last step begun
  std::atomic<long> publishedStep{-1};
  std::atomic<double> time{0.0};
  std::atomic<bool> windowClosed{false};
  std::atomic<bool> solverFinished{false};
  std::mutex mutex;
  std::condition_variable resume;

  /// The panel's buttons (UI thread).
  void setPaused(bool value) {
    {
      std::lock_guard lock(mutex);
      paused = value;
    }
    resume.notify_all();
  }
  void grantStep() {
    {
      std::lock_guard lock(mutex);
      ++stepsGranted;
    }
    resume.notify_all();
  }
  void closeWindow() {
    {
      std::lock_guard lock(mutex);
      windowClosed = true;
    }
    resume.notify_all();
  }
};

}  // namespace pbvr::gui
