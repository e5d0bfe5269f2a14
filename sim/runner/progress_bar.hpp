// A progress bar on stderr, drawn only when stderr is a terminal.
#pragma once

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

namespace stiction::runner {

/// Thread-safe: any worker may call tick(); redraws at most ~10 times a second.
class ProgressBar {
 public:
  ProgressBar(std::string label, long total);
  ~ProgressBar();  ///< finishes the line
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void tick();

  /// Whether the bar is drawn (stderr is a TTY and STICTION_NO_PROGRESS is unset).
  [[nodiscard]] bool visible() const noexcept { return visible_; }

 private:
  void draw(long done, bool final);

  std::string label_;
  long total_;
  std::atomic<long> done_{0};
  bool visible_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  std::mutex draw_mutex_;
};

}  // namespace stiction::runner
