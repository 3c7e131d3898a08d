#include "shapeprint/util/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace shapeprint {

ProgressBar::ProgressBar(std::string label, std::size_t total, bool enabled)
    : label_(std::move(label)),
      total_(total),
      enabled_(enabled && total > 0),
      tty_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::advance(std::size_t n) {
  if (!enabled_) return;
  std::size_t done = done_.fetch_add(n) + n;
  std::lock_guard<std::mutex> lock(mutex_);
  auto now = std::chrono::steady_clock::now();
  if (tty_) {
    if (now - last_draw_ < std::chrono::milliseconds(100) && done < total_) return;
    last_draw_ = now;
    draw(done, false);
  } else {
    std::size_t tenth = done * 10 / total_;
    if (tenth > last_drawn_tenth_ && done < total_) {
      last_drawn_tenth_ = tenth;
      draw(done, false);
    }
  }
}

void ProgressBar::finish() {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  draw(done_.load(), true);
}

void ProgressBar::draw(std::size_t done, bool final) {
  constexpr int kWidth = 30;
  done = std::min(done, total_);  // totals may be estimates
  double fraction = total_ ? static_cast<double>(done) / static_cast<double>(total_) : 1.0;
  int filled = static_cast<int>(fraction * kWidth);
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::string bar(filled, '#');
  bar.resize(kWidth, '.');
  std::fprintf(stderr, "%s%s [%s] %zu/%zu %.1fs%s", tty_ ? "\r" : "", label_.c_str(), bar.c_str(),
               done, total_, seconds, (final || !tty_) ? "\n" : "");
  std::fflush(stderr);
}

}  // namespace shapeprint
