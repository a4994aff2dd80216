#include "apps/demo_visualizer.hpp"

#include <chrono>
#include <cmath>

#include "util/clock.hpp"

namespace vki::apps {
namespace {

vki_array doubles(const double* data) { return {data, VKI_FLOAT64, 0}; }

}  // namespace

DemoVisualizer::DemoVisualizer(vkinsitu::Context& context, bool async) : context_(context) {
  if (async) thread_ = std::thread([this] { render_loop(); });
}

DemoVisualizer::~DemoVisualizer() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void DemoVisualizer::capture(const dem::Simulation& simulation, bool copy) {
  const dem::ParticleState& s = simulation.state();
  const std::size_t n = simulation.local_count();
  snapshot_.speed.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    snapshot_.speed[i] = std::sqrt(s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]);
  arrays_ = {};
  arrays_.count = n;
  arrays_.memory = VKI_MEMORY_HOST;
  arrays_.scalar = doubles(snapshot_.speed.data());
  if (!copy) {  // the simulation's arrays stay put until its next step
    arrays_.x = doubles(s.x.data()), arrays_.y = doubles(s.y.data());
    arrays_.z = doubles(s.z.data()), arrays_.radius = doubles(s.radius.data());
    return;
  }
  snapshot_.x.assign(s.x.begin(), s.x.begin() + n);
  snapshot_.y.assign(s.y.begin(), s.y.begin() + n);
  snapshot_.z.assign(s.z.begin(), s.z.begin() + n);
  snapshot_.radius.assign(s.radius.begin(), s.radius.begin() + n);
  arrays_.x = doubles(snapshot_.x.data()), arrays_.y = doubles(snapshot_.y.data());
  arrays_.z = doubles(snapshot_.z.data()), arrays_.radius = doubles(snapshot_.radius.data());
}

void DemoVisualizer::render(int64_t step) {
  context_.attach(arrays_);
  account(context_.visualize(step));
}

void DemoVisualizer::visualize_written(int64_t step, double write_ms) {
  totals_.snapshot_ms += write_ms;
  const Clock::time_point start = Clock::now();
  account(context_.visualize(step));
  totals_.waited_ms += ms_since(start);
}

void DemoVisualizer::account(const vki_frame_stats& stats) {
  VisTotals& t = totals_;
  t.frames += stats.rendered ? 1 : 0;
  t.prepare_ms += stats.prepare_ms, t.render_ms += stats.render_ms;
  t.composite_ms += stats.composite_ms, t.write_ms += stats.write_ms;
  t.visualize_ms += stats.total_ms;
  t.bytes_sent += static_cast<double>(stats.bytes_sent);
  t.bytes_received += static_cast<double>(stats.bytes_received);
  t.validation_messages = static_cast<double>(stats.validation_messages);
  if (stats.output[0] != '\0') frames_.emplace_back(stats.output);
}

void DemoVisualizer::visualize(const dem::Simulation& simulation, int64_t step) {
  if (!thread_.joinable()) {
    Clock::time_point start = Clock::now();
    capture(simulation, false);
    totals_.snapshot_ms += ms_since(start);
    start = Clock::now();
    render(step);
    totals_.waited_ms += ms_since(start);
    return;
  }
  wait_idle();  // the render thread reads the snapshot until then
  const Clock::time_point start = Clock::now();
  capture(simulation, true);
  std::lock_guard lock(mutex_);
  totals_.snapshot_ms += ms_since(start);
  job_ = step;
  busy_ = true;
  changed_.notify_all();
}

void DemoVisualizer::finish() {
  if (thread_.joinable()) wait_idle();
}

void DemoVisualizer::wait_idle() {
  const Clock::time_point start = Clock::now();
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [this] { return !busy_; });
  totals_.waited_ms += ms_since(start);
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void DemoVisualizer::render_loop() {
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [this] { return stop_ || job_; });
    if (stop_) return;
    const int64_t step = *std::exchange(job_, std::nullopt);
    lock.unlock();
    std::exception_ptr error;
    try {  // totals_ and frames_ are this thread's while busy_
      render(step);
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    error_ = error;
    busy_ = false;
    changed_.notify_all();
  }
}

}  // namespace vki::apps
