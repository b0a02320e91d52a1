// OctoMap per-ping cost against the previous implementation, side by side in one run:
//   map_bench [CONFIG_YAML] [--pings N]
// A survey of N pings (default 1500, about the under_ice run) with the simulation's map
// configuration (default config/sonar_detection_sim.yaml): the vehicle runs 0.1 m per ping
// along a 150 m line next to an irregular ice wall with blocks in front of it, diving from 5
// to 25 m with its heading sweeping, 512 beams over 60 deg; every beam that meets the wall or
// a block returns its range.
// Per ping it times
//   now:      insertScan + occupiedVoxelCentres() (the set of occupied leaves kept per scan);
//   previous: insertScan + updateInnerOccupancy + the walk over every leaf for the occupied
//             centres (what insertScan and occupiedVoxelCentres did before), on the same map;
// and checks that both give the same centres. Medians over the first and the last 200 pings
// show how the cost grows with the map.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include <octomap/OcTree.h>

#include "hrov_sonar/config.h"
#include "hrov_sonar/obstacle_map.h"

#ifndef HROV_SONAR_CONFIG_DIR
#define HROV_SONAR_CONFIG_DIR "config"
#endif

namespace {

using Clock = std::chrono::steady_clock;
double ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// Range along a horizontal ray from (ox, oy) with direction (dx, dy) to the wall
// y = 30 + 4 sin(x / 7) (marched at 0.25 m) or to one of the blocks (circles), +inf if none
// within max_range.
double castRay(double ox, double oy, double dx, double dy, double max_range) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 12; ++i) {  // blocks of radius 2 m every 12 m, 18 m off the track
    const double cx = 6.0 + 12.0 * i, cy = 18.0 + 3.0 * std::sin(i * 1.7), r = 2.0;
    const double fx = ox - cx, fy = oy - cy, b = fx * dx + fy * dy, c = fx * fx + fy * fy - r * r;
    const double disc = b * b - c;
    if (disc >= 0.0) {
      const double t = -b - std::sqrt(disc);
      if (t > 0.0) best = std::min(best, t);
    }
  }
  for (double t = 0.25; t < std::min(best, max_range); t += 0.25) {
    const double x = ox + t * dx, y = oy + t * dy;
    if (y >= 30.0 + 4.0 * std::sin(x / 7.0)) return t;
  }
  return best < max_range ? best : std::numeric_limits<double>::infinity();
}

}  // namespace

int main(int argc, char** argv) {
  std::string file = std::string(HROV_SONAR_CONFIG_DIR) + "/sonar_detection_sim.yaml";
  int pings = 1500;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--pings" && i + 1 < argc) {
      pings = std::atoi(argv[++i]);
      if (pings < 10) {
        std::cerr << "map_bench: --pings must be >= 10\n";
        return 2;
      }
    } else if (!a.empty() && a[0] == '-') {
      std::cerr << "usage: map_bench [CONFIG_YAML] [--pings N]\n";
      return 2;
    } else {
      file = a;
    }
  }
  try {
    const hrov_sonar::SonarPipelineConfig cfg = hrov_sonar::loadSonarConfig(file);
    hrov_sonar::ObstacleMap map(cfg.octomap);
    const int beams = 512;
    std::vector<double> t_insert, t_now, t_prev;
    std::size_t occupied = 0;
    for (int k = 0; k < pings; ++k) {
      // Along the line, diving from 5 to 25 m, the heading sweeping +-69 deg about the wall's
      // direction (as the under_ice run: approach, close-up, dive; every depth has its own
      // voxel layer of cleared water).
      const double x = 0.1 * k, y = 0.0, yaw = 0.6 + 1.2 * std::sin(0.005 * k);
      const double depth = 5.0 + 20.0 * k / pings;
      hrov_sonar::SonarScan scan;
      scan.max_range_m = cfg.max_range_m;
      for (int b = 0; b < beams; ++b) {
        hrov_sonar::SonarBeam beam;
        beam.bearing_rad = cfg.fov_rad * ((b + 0.5) / beams - 0.5);
        const double a = yaw + beam.bearing_rad;
        const double r = castRay(x, y, std::cos(a), std::sin(a), cfg.max_range_m);
        if (std::isfinite(r)) beam.hit_ranges_m = {r, r + 0.1, r + 0.2};  // a few rows of echo
        scan.beams.push_back(beam);
      }
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.translation() = Eigen::Vector3d(x, y, depth);
      pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      const auto t0 = Clock::now();
      map.insertScan(scan, pose);
      const auto t1 = Clock::now();
      const std::vector<Eigen::Vector3d> now = map.occupiedVoxelCentres();
      const auto t2 = Clock::now();
      // The previous implementation: every inner node refreshed after the scan (tree() does it
      // now, on demand), then a walk over all leaves for the occupied centres.
      const octomap::OcTree& tree = map.tree();
      std::vector<Eigen::Vector3d> prev;
      for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it)
        if (tree.isNodeOccupied(*it))
          prev.emplace_back(it.getCoordinate().x(), it.getCoordinate().y(), it.getCoordinate().z());
      const auto t3 = Clock::now();
      if (prev != now) {
        std::cerr << "map_bench: ping " << k
                  << ": the occupied centres differ from the full walk\n";
        return 1;
      }
      t_insert.push_back(ms(t0, t1));
      t_now.push_back(ms(t0, t1) + ms(t1, t2));
      t_prev.push_back(ms(t0, t1) + ms(t2, t3));
      occupied = now.size();
    }
    auto window = [](const std::vector<double>& v, bool last) {
      const std::size_t n = std::min<std::size_t>(200, v.size());
      return median(last ? std::vector<double>(v.end() - n, v.end())
                         : std::vector<double>(v.begin(), v.begin() + n));
    };
    std::printf(
        "map_bench: %d pings, %d beams, resolution %.2f m, clear stride %d: %zu occupied voxels, "
        "%zu leaves at the end\n",
        pings, beams, cfg.octomap.resolution_m, cfg.octomap.clear_beam_stride, occupied,
        map.numLeaves());
    std::printf(
        "map_bench: per ping (insert + occupied centres), median of the first / last 200 pings:\n");
    std::printf("  now       %.3f / %.3f ms (insertScan alone %.3f / %.3f ms)\n",
                window(t_now, false), window(t_now, true), window(t_insert, false),
                window(t_insert, true));
    std::printf("  previous  %.3f / %.3f ms (+ full inner-node update and leaf walk)\n",
                window(t_prev, false), window(t_prev, true));
    std::printf("  ratio     %.2fx / %.2fx; whole run median %.3f vs %.3f ms (%.2fx)\n",
                window(t_prev, false) / window(t_now, false),
                window(t_prev, true) / window(t_now, true), median(t_now), median(t_prev),
                median(t_prev) / median(t_now));
  } catch (const std::exception& e) {
    std::cerr << "map_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
