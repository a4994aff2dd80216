// One worker thread that runs one job at a time, for work that overlaps the caller's (a frame
// rendered while the simulation steps, a PNG encoded while it renders the next). At most one job
// is in flight, so what the jobs hold stays bounded; a job's exception is rethrown to the caller
// by the next post() (after it has started its own job) or wait().
#pragma once

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace vki {

class BackgroundJob {
 public:
  BackgroundJob();
  ~BackgroundJob();  // finishes the job in flight; an error it raises is dropped
  BackgroundJob(const BackgroundJob&) = delete;
  BackgroundJob& operator=(const BackgroundJob&) = delete;

  // Waits for the job in flight, starts `job` on the worker thread, then rethrows the error of
  // the job that ended, if any: one failed job never costs the next.
  void post(std::function<void()> job);
  // Waits until no job is in flight; rethrows the error of the one that just ended, if any.
  void wait();

 private:
  void run();

  std::mutex mutex_;  // guards everything below but the thread
  std::condition_variable changed_;
  std::function<void()> job_;  // posted, not yet started
  bool busy_ = false, stop_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace vki
