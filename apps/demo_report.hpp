// What a demo run measured, as the closing table (text) or one JSON object (--json, the input of
// bench/demo_overhead.sh). Times are the maximum over the ranks: the slowest rank sets the pace.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "apps/demo_options.hpp"
#include "apps/demo_visualizer.hpp"

namespace vki::apps {

struct DemoReport {
  const DemoPlan* plan = nullptr;
  int ranks = 1;
  double wall_ms = 0;        // the stepping loop with its frames, start to finish
  double simulation_ms = 0;  // the main thread in dem::Simulation::step
  double exchange_ms = 0;    // of which migration and halo exchange between the ranks' slabs
  VisTotals vis;
  std::string video;  // where the MP4 went, or why there is none
};

// The main thread's cost of visualization: the snapshot plus the time it waited for frames.
double visible_vis_ms(const DemoReport& r);
// The same after the first frame (whose setup a long run pays once).
double steady_vis_ms(const DemoReport& r);
// visualize time the simulation did not wait for (0 when synchronous).
double hidden_vis_ms(const DemoReport& r);

void print_demo_table(const DemoReport& r);
nlohmann::json demo_json(const DemoReport& r);

}  // namespace vki::apps
