// A thread-safe progress bar on stderr: redrawn in place on a terminal, a line per 10 % otherwise.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace shapeprint {

class ProgressBar {
 public:
  /// `enabled == false` makes every call a no-op (used for single, short jobs and --quiet).
  ProgressBar(std::string label, std::size_t total, bool enabled = true);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  /// Marks `n` more units done; safe to call from several threads.
  void advance(std::size_t n = 1);
  /// Draws the final state and ends the line.
  void finish();

 private:
  void draw(std::size_t done, bool final);

  std::string label_;
  std::size_t total_;
  bool enabled_;
  bool tty_;
  bool finished_ = false;
  std::atomic<std::size_t> done_{0};
  std::size_t last_drawn_tenth_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  std::mutex mutex_;
};

}  // namespace shapeprint
