#pragma once
/// A one-line progress bar on stderr (objects done / total, grasps/s, time left), drawn only
/// when stderr is a terminal and not silenced; safe to call from several threads.
#include <chrono>
#include <cstddef>
#include <mutex>

namespace primgrasp::cli {

class ProgressBar {
 public:
  /// `total` inputs to do; `enabled` false draws nothing (--quiet, or not a terminal).
  ProgressBar(std::size_t total, bool enabled);
  /// One more input done, with the grasps it stored.
  void advance(std::size_t grasps);
  /// Clears the line (when drawn).
  void finish();

  /// Whether stderr is a terminal.
  static bool stderr_is_terminal();

 private:
  void draw();

  std::mutex mutex_;
  std::size_t total_, done_ = 0, grasps_ = 0;
  bool enabled_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace primgrasp::cli
