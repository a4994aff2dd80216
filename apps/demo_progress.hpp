// The demo's progress bar on stderr: on a terminal one line redrawn in place (at most ten times a
// second), otherwise (a log, a CI job) a plain line at every tenth of the run.
#pragma once

#include <chrono>
#include <cstdint>

namespace vki::apps {

class DemoProgress {
 public:
  // Silent unless `enabled` (rank 0 only).
  DemoProgress(uint64_t total_steps, bool enabled);
  void update(uint64_t step, uint64_t frames);
  void finish(uint64_t frames);

 private:
  void draw(uint64_t step, uint64_t frames, bool final_line);

  using Clock = std::chrono::steady_clock;
  uint64_t total_;
  bool enabled_, tty_;
  Clock::time_point start_, last_draw_;
  uint64_t next_tenth_ = 1;
};

}  // namespace vki::apps
