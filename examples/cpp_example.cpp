// A tiny particle "simulation" visualized in situ through the C++ API: particles orbit the z
// axis in the simulation's own array of structs (double precision), which vkinsitu reads in
// place (attach); every 4th step is rendered to OUT_DIR/cpp_frame_NNN.png. A config file, if
// given, replaces the built-in settings.
//
//   cpp_example [OUT_DIR [CONFIG.json]]      exit status 0 when every frame was written
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>
#include <vkinsitu/vkinsitu.hpp>

struct Particle {  // the simulation's layout: vkinsitu reads x, y, z and radius by stride
  double position[3];
  double radius;
  double angle, height;
};

int main(int argc, char** argv) {
  const std::string out_dir = argc > 1 ? argv[1] : ".";
  try {
    vkinsitu::Config config = argc > 2 ? vkinsitu::Config::load(argv[2]) : vkinsitu::Config();
    if (argc <= 2) {
      config.width = 128;
      config.height = 128;
      config.every = 4;
      config.color_by = VKI_COLOR_ID;
      config.view = VKI_VIEW_TOP;
      std::snprintf(config.output, sizeof config.output, "%s/cpp_frame_{step:03}.png",
                    out_dir.c_str());
    }
    vkinsitu::Context vis(config);

    std::vector<Particle> particles(300);
    for (size_t i = 0; i < particles.size(); ++i)
      particles[i] = {{0, 0, 0}, 0.03 + 0.02 * (i % 3), 0.1 * i, 0.002 * i};
    vki_particle_arrays arrays{};
    arrays.count = particles.size();
    arrays.memory = VKI_MEMORY_HOST;
    arrays.xyz = {particles[0].position, VKI_FLOAT64, sizeof(Particle)};
    arrays.radius = {&particles[0].radius, VKI_FLOAT64, sizeof(Particle)};
    vis.attach(arrays);

    int frames = 0;
    for (int64_t step = 0; step <= 12; ++step) {
      for (Particle& p : particles) {  // inner particles orbit faster
        const double r = 0.2 + 0.8 * p.height;
        p.angle += 0.05 / r;
        p.position[0] = r * std::cos(p.angle);
        p.position[1] = r * std::sin(p.angle);
        p.position[2] = p.height;
      }
      const vki_frame_stats stats = vis.visualize(step);
      if (!stats.rendered) continue;
      if (stats.validation_messages != 0) {
        std::cerr << "cpp_example: " << stats.validation_messages << " validation messages\n";
        return 1;
      }
      if (!std::ifstream(stats.output)) {
        std::cerr << "cpp_example: step " << step << ": " << stats.output << " is missing\n";
        return 1;
      }
      ++frames;
      std::printf("step %2lld: %s, %llu in view, composite %.2f ms, write %.2f ms\n",
                  (long long)step, stats.output, (unsigned long long)stats.particles_in_view,
                  stats.composite_ms, stats.write_ms);
    }
    vis.finalize();
    return frames > 0 ? 0 : 1;
  } catch (const vkinsitu::Error& e) {
    std::cerr << "cpp_example: " << e.what() << "\n";
    return 1;
  }
}
