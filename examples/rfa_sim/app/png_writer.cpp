#include "png_writer.hpp"

#include <chrono>

namespace rfa::app {

PngWriter::PngWriter(bool background) : background_(background) {
  if (background_) thread_ = std::thread([this] { run(); });
}

PngWriter::~PngWriter() {
  if (!background_) return;
  {
    std::unique_lock lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void PngWriter::throwFailure() {
  if (!failure_) return;
  const std::exception_ptr failure = failure_;
  failure_ = nullptr;
  std::rethrow_exception(failure);
}

void PngWriter::write(std::string path, const pbvr::Image& image) {
  if (!background_) {
    const auto start = std::chrono::steady_clock::now();
    pbvr::writePng(path, image);
    std::unique_lock lock(mutex_);
    encodeMs_ +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return;
  }
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return queue_.size() < kMaxQueued || failure_; });
  throwFailure();
  queue_.emplace_back(std::move(path), image);
  changed_.notify_all();
}

void PngWriter::finish() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return (queue_.empty() && !writing_) || failure_; });
  throwFailure();
}

double PngWriter::encodeMs() const {
  std::unique_lock lock(mutex_);
  return encodeMs_;
}

void PngWriter::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return !queue_.empty() || stopping_; });
    if (queue_.empty()) return;  // stopping, and nothing left
    auto [path, image] = std::move(queue_.front());
    queue_.pop_front();
    writing_ = true;
    lock.unlock();
    const auto start = std::chrono::steady_clock::now();
    std::exception_ptr failure;
    try {
      pbvr::writePng(path, image);
    } catch (...) {
      failure = std::current_exception();
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    lock.lock();
    writing_ = false;
    encodeMs_ += ms;
    if (failure && !failure_) {
      failure_ = failure;
      queue_.clear();  // the files after a failed one are not written
    }
    changed_.notify_all();
  }
}

}  // namespace rfa::app
