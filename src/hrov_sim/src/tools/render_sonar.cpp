// Renders one forward-looking sonar frame offline.
//   render_sonar --world FILE --pose N,E,D,YAW_DEG --raw raw.png [--display fan.png]
//                [--time T] [--seed S] [--rows H] [--rays N] [--tilt DEG] [--truth truth.csv]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>

#include "hrov_common/angles.h"
#include "hrov_sim/sonar_sim.h"
#include "pose_arg.h"

namespace {
void usage() {
  std::cerr
      << "usage: render_sonar --world FILE --pose N,E,D,YAW_DEG --raw raw.png [--display fan.png]\n"
         "                    [--time T] [--seed S] [--rows H] [--rays N] [--tilt DEG] [--truth "
         "truth.csv]\n";
}
}  // namespace

int main(int argc, char** argv) {
  std::string world_file, raw_out, disp_out, truth_out, pose_s;
  double t = 0;
  unsigned long long seed = 1;
  hrov_sim::SonarConfig cfg;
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
      else if (a == "--raw")
        raw_out = next();
      else if (a == "--display")
        disp_out = next();
      else if (a == "--truth")
        truth_out = next();
      else if (a == "--time")
        t = std::stod(next());
      else if (a == "--seed")
        seed = std::stoull(next());
      else if (a == "--rows")
        cfg.rows = std::stoi(next());
      else if (a == "--rays")
        cfg.rays_per_beam = std::stoi(next());
      else if (a == "--tilt")
        cfg.mount_tilt_deg = std::stod(next());
      else if (a == "-h" || a == "--help") {
        usage();
        return 0;
      } else
        throw std::invalid_argument("unknown argument " + a);
    }
    if (world_file.empty() || pose_s.empty() || raw_out.empty()) {
      usage();
      return 2;
    }
    hrov_sim::VehiclePose pose;
    if (!hrov_sim::parsePoseArg(pose_s, &pose))
      throw std::invalid_argument("--pose: expected N,E,D,YAW_DEG, got '" + pose_s + "'");
    const hrov_sim::World world = hrov_sim::World::loadFile(world_file);
    const hrov_sim::SonarSimulator sim(cfg);
    const auto t0 = std::chrono::steady_clock::now();
    const hrov_sim::SonarFrame f = sim.render(world, pose, t, seed);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!cv::imwrite(raw_out, f.raw)) throw std::runtime_error("cannot write " + raw_out);
    if (!disp_out.empty() && !cv::imwrite(disp_out, sim.displayImage(f.raw)))
      throw std::runtime_error("cannot write " + disp_out);
    if (!truth_out.empty()) {
      std::ofstream o(truth_out);
      o << "beam,bearing_deg,obstacle_range_m,obstacle,first_range_m\n";
      for (size_t b = 0; b < f.truth.size(); ++b) {
        const auto& bt = f.truth[b];
        o << b << ',' << bt.bearing_rad * hrov::kRadToDeg << ',' << bt.obstacle_range_m << ','
          << (bt.obstacle >= 0 ? f.obstacle_names[bt.obstacle] : "") << ',' << bt.first_range_m
          << '\n';
      }
    }
    std::printf("render_sonar: %s, %dx%d, %.2f ms\n", world.name.c_str(), f.raw.cols, f.raw.rows,
                ms);
  } catch (const std::exception& e) {
    std::cerr << "render_sonar: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
