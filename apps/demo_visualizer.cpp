#include "apps/demo_visualizer.hpp"

#include <chrono>
#include <cmath>

#include "util/clock.hpp"

namespace vki::apps {
namespace {

vki_array doubles(const double* data) { return {data, VKI_FLOAT64, 0}; }

}  // namespace

DemoVisualizer::DemoVisualizer(vkinsitu::Context& context, DemoRanks& ranks, bool async)
    : context_(context), ranks_(ranks) {
  if (async) worker_.emplace();
}

// Rank-local work the ranks do not agree on: a failure here (out of host memory) stops them all.
void DemoVisualizer::capture(const dem::Simulation& simulation, bool copy) {
  step_or_stop_all(ranks_, [&] {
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
  });
}

void DemoVisualizer::render(int64_t step) {
  context_.attach(arrays_);
  account(context_.visualize(step));
}

void DemoVisualizer::begin_frame() {
  if (begun_++ == 1) totals_.first_frame_ms = totals_.snapshot_ms + totals_.waited_ms;
}

void DemoVisualizer::visualize_written(int64_t step, double write_ms) {
  begin_frame();
  totals_.snapshot_ms += write_ms;
  const Clock::time_point start = Clock::now();
  account(context_.visualize(step));
  totals_.waited_ms += ms_since(start);
}

void DemoVisualizer::account(const vki_frame_stats& stats) {
  VisTotals& t = totals_;
  if (t.frames == 0 && stats.rendered) t.first_stats = stats;
  t.frames += stats.rendered ? 1 : 0;
  t.prepare_ms += stats.prepare_ms, t.render_ms += stats.render_ms;
  t.composite_ms += stats.composite_ms, t.write_ms += stats.write_ms;
  t.visualize_ms += stats.total_ms;
  t.bytes_sent += static_cast<double>(stats.bytes_sent);
  t.bytes_received += static_cast<double>(stats.bytes_received);
  t.validation_messages = static_cast<double>(stats.validation_messages);
  if (stats.float32_step_per_radius > t.float32_step_per_radius) {
    t.float32_position_step = stats.float32_position_step;
    t.float32_step_per_radius = stats.float32_step_per_radius;
  }
  if (stats.output[0] != '\0') frames_.emplace_back(stats.output);
}

void DemoVisualizer::visualize(const dem::Simulation& simulation, int64_t step) {
  if (!worker_) {
    begin_frame();
    Clock::time_point start = Clock::now();
    capture(simulation, false);
    totals_.snapshot_ms += ms_since(start);
    start = Clock::now();
    render(step);
    totals_.waited_ms += ms_since(start);
    return;
  }
  wait_idle();  // the render thread reads the snapshot until then
  begin_frame();
  const Clock::time_point start = Clock::now();
  capture(simulation, true);
  totals_.snapshot_ms += ms_since(start);
  // totals_ and frames_ are the render thread's until the next wait_idle.
  worker_->post([this, step] { render(step); });
}

void DemoVisualizer::finish() {
  if (worker_) wait_idle();
  if (begun_ == 1) begin_frame();  // one frame in all: it was the first
}

void DemoVisualizer::wait_idle() {
  const Clock::time_point start = Clock::now();
  try {
    worker_->wait();
  } catch (...) {
    totals_.waited_ms += ms_since(start);
    throw;
  }
  totals_.waited_ms += ms_since(start);
}

}  // namespace vki::apps
