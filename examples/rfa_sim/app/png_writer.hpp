// pbvr-rfa's PNG files, encoded on a thread of their own when pbvr renders
// on the GPU under a GPU budget (InSituView says when): encoding (about 5 ms a field and frame at
// 800x600) stays out of the time loop, and out of the wall time whose share the GPU budget
// (--gpu-budget) gives the renderer. On the CPU backend the renderer's
// threads take every core, so a thread of the PNGs' own would only take
// turns with them (measured on 2 cores: the wall time grew 9%); they are
// written in the loop there.
#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <utility>

#include "pbvr/image.hpp"

namespace rfa::app {

class PngWriter {
 public:
  /// background: on a thread of its own; false: in write().
  explicit PngWriter(bool background);
  /// Waits for the queued files (a failure then is dropped: finish() reports it).
  ~PngWriter();
  PngWriter(const PngWriter&) = delete;
  PngWriter& operator=(const PngWriter&) = delete;

  /// Queues a copy of `image` for `path`, waiting while kMaxQueued images
  /// wait to be written (the memory stays bounded). Throws the first failure
  /// of a file queued before (pbvr::FileError), and queues nothing then.
  void write(std::string path, const pbvr::Image& image);
  /// Waits until every queued file is written; throws the first failure.
  void finish();
  /// Milliseconds the thread spent encoding and writing, so far.
  double encodeMs() const;

  static constexpr std::size_t kMaxQueued = 4;

 private:
  void run();
  void throwFailure();  // with mutex_ held

  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::pair<std::string, pbvr::Image>> queue_;
  const bool background_;
  bool writing_ = false, stopping_ = false;
  std::exception_ptr failure_;
  double encodeMs_ = 0.0;
  std::thread thread_;  // last: starts once the members above exist (background only)
};

}  // namespace rfa::app
