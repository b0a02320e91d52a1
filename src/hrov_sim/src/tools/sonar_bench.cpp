// Median frame time of the sonar (and camera) simulators on the under_ice world, one core.
//   sonar_bench [WORLD_FILE] [--frames N]
// Default world: the package's worlds/under_ice.yaml (path given at build time).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "hrov_common/angles.h"
#include "hrov_sim/camera_sim.h"
#include "hrov_sim/sonar_sim.h"

#ifndef HROV_SIM_WORLDS_DIR
#define HROV_SIM_WORLDS_DIR "worlds"
#endif

int main(int argc, char** argv) {
  std::string file = std::string(HROV_SIM_WORLDS_DIR) + "/under_ice.yaml";
  int frames = 30;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--frames" && i + 1 < argc) frames = std::max(1, std::atoi(argv[++i]));
    else file = a;
  }
  try {
    const hrov_sim::World w = hrov_sim::World::loadFile(file);
    const hrov_sim::SonarSimulator sonar;
    const hrov_sim::CameraSimulator cam;
    auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    };
    std::vector<double> ts, tc;
    for (int i = 0; i < frames; ++i) {
      hrov_sim::VehiclePose p;
      // A pass along the arc of the iceberg, looking at it.
      p.position_ned = {5.0 + 1.0 * i, 0.0, 10.0};
      p.yaw = (10.0 + i) * hrov::kDegToRad;
      auto t0 = std::chrono::steady_clock::now();
      const hrov_sim::SonarFrame f = sonar.render(w, p, 0.5 * i, i);
      ts.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      if (i < 5) {
        t0 = std::chrono::steady_clock::now();
        const cv::Mat img = cam.render(w, p, 0.5 * i, i);
        tc.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      }
    }
    const auto& c = sonar.config();
    std::printf("sonar_bench: world %s, %d beams x %d rows, %d rays/beam, %.0f m: median %.2f ms/frame (%d frames)\n",
                w.name.c_str(), c.beams, c.rows, c.rays_per_beam, c.max_range_m, median(ts), frames);
    std::printf("sonar_bench: camera %dx%d: median %.1f ms/frame (%zu frames)\n", cam.config().width,
                cam.config().height, median(tc), tc.size());
  } catch (const std::exception& e) {
    std::cerr << "sonar_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
