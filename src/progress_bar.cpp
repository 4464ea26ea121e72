#include "progress_bar.hpp"

#include <unistd.h>

#include <cstdio>
#include <string>

namespace primgrasp::cli {

ProgressBar::ProgressBar(std::size_t total, bool enabled) : total_(total), enabled_(enabled) {
  if (enabled_) draw();
}

bool ProgressBar::stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

void ProgressBar::advance(std::size_t grasps) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  grasps_ += grasps;
  if (enabled_) draw();
}

void ProgressBar::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (enabled_) std::fprintf(stderr, "\r\033[K");
}

void ProgressBar::draw() {
  constexpr int kWidth = 30;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double fraction = total_ == 0 ? 1.0 : static_cast<double>(done_) / total_;
  const int filled = static_cast<int>(fraction * kWidth);
  const std::string bar = std::string(filled, '#') + std::string(kWidth - filled, '.');
  const double rate = seconds > 0.0 ? grasps_ / seconds : 0.0;
  const double left = done_ == 0 ? 0.0 : seconds / done_ * (total_ - done_);
  std::fprintf(stderr, "\r[%s] %zu/%zu objects, %.1f grasps/s, %d:%02d left\033[K", bar.c_str(),
               done_, total_, rate, static_cast<int>(left) / 60, static_cast<int>(left) % 60);
  std::fflush(stderr);
}

}  // namespace primgrasp::cli
