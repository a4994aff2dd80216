#include "apps/demo_progress.hpp"

#include <unistd.h>

#include <cstdio>
#include <string>

namespace vki::apps {

DemoProgress::DemoProgress(uint64_t total_steps, bool enabled)
    : total_(total_steps),
      enabled_(enabled),
      tty_(isatty(STDERR_FILENO) == 1),
      start_(Clock::now()),
      last_draw_(start_) {}

void DemoProgress::update(uint64_t step, uint64_t frames) {
  if (!enabled_) return;
  if (tty_) {
    if (Clock::now() - last_draw_ < std::chrono::milliseconds(100)) return;
    draw(step, frames, false);
  } else if (step * 10 >= next_tenth_ * total_) {
    while (step * 10 >= next_tenth_ * total_) ++next_tenth_;
    draw(step, frames, false);
  }
}

void DemoProgress::finish(uint64_t frames) {
  if (enabled_ && tty_) draw(total_, frames, true);
}

void DemoProgress::draw(uint64_t step, uint64_t frames, bool final_line) {
  last_draw_ = Clock::now();
  const double seconds = std::chrono::duration<double>(last_draw_ - start_).count();
  const double rate = seconds > 0 ? step / seconds : 0;
  const double fraction = total_ > 0 ? static_cast<double>(step) / total_ : 1;
  constexpr int kWidth = 24;
  const int filled = static_cast<int>(fraction * kWidth);
  const std::string bar = std::string(filled, '#') + std::string(kWidth - filled, '.');
  char eta[32] = "ETA --";
  if (rate > 0) std::snprintf(eta, sizeof eta, "ETA %.0f s", (total_ - step) / rate);
  std::fprintf(stderr, "%s%3.0f%% [%s] step %llu/%llu  %.1f steps/s  frames %llu  %s%s",
               tty_ ? "\r" : "", 100 * fraction, bar.c_str(), static_cast<unsigned long long>(step),
               static_cast<unsigned long long>(total_), rate,
               static_cast<unsigned long long>(frames), final_line ? "done" : eta,
               tty_ && !final_line ? "\033[K" : "\n");
  std::fflush(stderr);
}

}  // namespace vki::apps
