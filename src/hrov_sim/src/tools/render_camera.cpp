// Renders one bow-camera frame offline.
//   render_camera --world FILE --pose N,E,D,YAW_DEG --out cam.png [--time T] [--seed S]
//                 [--hfov DEG] [--tilt DEG]
#include <chrono>
#include <cstdio>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>

#include "hrov_common/angles.h"
#include "hrov_sim/camera_sim.h"
#include "pose_arg.h"

int main(int argc, char** argv) {
  std::string world_file, out, pose_s;
  double t = 0;
  unsigned long long seed = 1;
  hrov_sim::CameraConfig cfg;
  auto usage = [] {
    std::cerr << "usage: render_camera --world FILE --pose N,E,D,YAW_DEG --out cam.png [--time T] "
                 "[--seed S]"
                 " [--hfov DEG] [--tilt DEG]\n";
  };
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto next = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument("missing value after " + a);
        return argv[++i];
      };
      if (a == "--world")
        world_file = next();
      else if (a == "--pose")
        pose_s = next();
      else if (a == "--out")
        out = next();
      else if (a == "--time")
        t = std::stod(next());
      else if (a == "--seed")
        seed = std::stoull(next());
      else if (a == "--hfov")
        cfg.hfov_deg = std::stod(next());
      else if (a == "--tilt")
        cfg.tilt_deg = std::stod(next());
      else if (a == "-h" || a == "--help") {
        usage();
        return 0;
      } else
        throw std::invalid_argument("unknown argument " + a);
    }
    if (world_file.empty() || pose_s.empty() || out.empty()) {
      usage();
      return 2;
    }
    hrov_sim::VehiclePose pose;
    if (!hrov_sim::parsePoseArg(pose_s, &pose))
      throw std::invalid_argument("--pose: expected N,E,D,YAW_DEG, got '" + pose_s + "'");
    const hrov_sim::World world = hrov_sim::World::loadFile(world_file);
    const hrov_sim::CameraSimulator cam(cfg);
    const auto t0 = std::chrono::steady_clock::now();
    const cv::Mat img = cam.render(world, pose, t, seed);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!cv::imwrite(out, img)) throw std::runtime_error("cannot write " + out);
    std::printf("render_camera: %s, %dx%d, %.1f ms\n", world.name.c_str(), img.cols, img.rows, ms);
  } catch (const std::exception& e) {
    std::cerr << "render_camera: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
