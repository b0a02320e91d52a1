// Median frame time of the sonar (and camera) simulators on the under_ice world, one core: the
// sonar with its current last stage against the previous one (sonarUsePreviousFinish; same image,
// checked frame by frame), and the sonar display fan against its previous implementation
// (float-map remap with the outside at (-1, -1), cvtColor + LUT + masked copy), each pair
// interleaved in the same run (the order alternates from frame to frame).
//   sonar_bench [WORLD_FILE] [--frames N]
// Default world: the package's worlds/under_ice.yaml (path given at build time).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hrov_common/angles.h"
#include "hrov_sim/camera_sim.h"
#include "hrov_sim/sonar_sim.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#ifndef HROV_SIM_WORLDS_DIR
#define HROV_SIM_WORLDS_DIR "worlds"
#endif

int main(int argc, char** argv) {
  std::string file = std::string(HROV_SIM_WORLDS_DIR) + "/under_ice.yaml";
  int frames = 30;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--frames" && i + 1 < argc)
      frames = std::max(1, std::atoi(argv[++i]));
    else
      file = a;
  }
  try {
    const hrov_sim::World w = hrov_sim::World::loadFile(file);
    const hrov_sim::SonarSimulator sonar;
    const hrov_sim::CameraSimulator cam;
    auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    };
    cv::Mat map_x, map_y;
    sonar.displayMaps(&map_x, &map_y);
    const cv::Mat mask = sonar.displayMask();
    cv::Mat palette(1, 256, CV_8UC3);  // any 3-channel table: the baseline's cost, not its colours
    for (int i = 0; i < 256; ++i) palette.at<cv::Vec3b>(0, i) = cv::Vec3b(i, i / 2, 255 - i);
    auto previous_display = [&](const cv::Mat& raw) {
      cv::Mat fan, grey3, colour;
      cv::remap(raw, fan, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
      cv::cvtColor(fan, grey3, cv::COLOR_GRAY2BGR);
      cv::LUT(grey3, palette, colour);
      cv::Mat out = cv::Mat::zeros(colour.size(), CV_8UC3);
      colour.copyTo(out, mask);
      return out;
    };
    std::vector<double> ts, tsp, tc, td, tb;
    int differing = 0;
    for (int i = 0; i < frames; ++i) {
      hrov_sim::VehiclePose p;
      // A pass along the arc of the iceberg, looking at it.
      p.position_ned = {5.0 + 1.0 * i, 0.0, 10.0};
      p.yaw = (10.0 + i) * hrov::kDegToRad;
      hrov_sim::SonarFrame f, fp;
      for (int k = 0; k < 2; ++k) {
        const bool previous = (k == 0) == (i % 2 == 0);
        hrov_sim::sonarUsePreviousFinish(previous);
        const auto t0 = std::chrono::steady_clock::now();
        (previous ? fp : f) = sonar.render(w, p, 0.5 * i, i);
        (previous ? tsp : ts)
            .push_back(
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                    .count());
      }
      hrov_sim::sonarUsePreviousFinish(false);
      differing += cv::countNonZero(f.raw != fp.raw);
      std::chrono::steady_clock::time_point t0;
      for (int k = 0; k < 3; ++k) {
        t0 = std::chrono::steady_clock::now();
        const cv::Mat base = previous_display(f.raw);
        tb.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
        t0 = std::chrono::steady_clock::now();
        const cv::Mat disp = sonar.displayImage(f.raw);
        td.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
        if (disp.size() != base.size()) throw std::runtime_error("display sizes differ");
      }
      if (i < 5) {
        t0 = std::chrono::steady_clock::now();
        const cv::Mat img = cam.render(w, p, 0.5 * i, i);
        tc.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
      }
    }
    const auto& c = sonar.config();
    std::printf(
        "sonar_bench: world %s, %d beams x %d rows, %d rays/beam, %.0f m: median %.2f ms/frame, "
        "previous last stage %.2f ms (%.2fx, %d frames each, interleaved; pixels differing: %d)\n",
        w.name.c_str(), c.beams, c.rows, c.rays_per_beam, c.max_range_m, median(ts), median(tsp),
        median(tsp) / median(ts), frames, differing);
    std::printf("sonar_bench: camera %dx%d: median %.1f ms/frame (%zu frames)\n",
                cam.config().width, cam.config().height, median(tc), tc.size());
    std::printf(
        "sonar_bench: display fan %dx%d: median %.3f ms, previous implementation %.3f ms (%.2fx, "
        "%zu each, "
        "interleaved)\n",
        c.display_width, c.display_height, median(td), median(tb), median(tb) / median(td),
        td.size());
    if (differing) {
      std::fprintf(stderr, "sonar_bench: the two last stages gave different images\n");
      return 1;
    }
  } catch (const std::exception& e) {
    std::cerr << "sonar_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
