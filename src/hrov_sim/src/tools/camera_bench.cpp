// Camera simulator speed, side by side with the previous implementations (issue 18):
// renderCameraReference (camera_sim_reference.cpp, the renderer before issue 18),
// renderCameraPrevious (camera_sim_previous.cpp, after the fourth speed-up, 1 thread) and
// CameraSimulator::render with 1 thread and with 2 threads (CameraConfig::threads), the four
// interleaved in the same run on the same poses (render shades in single precision since the
// third step of issue 18, so its image may differ from the reference's by a grey level in
// rare channel values; since the fourth step render and previous agree bit for bit (the fifth
// step too, with AVX2 or SSE2 shading kernels alike), and
// render's 1- and 2-thread images too). Prints median wall-clock frame times, their
// ratios, the process CPU time per frame (the fair measure on a loaded machine; with 2 threads
// it adds both threads' time), and how far the images differ from the reference's (max /
// mean absolute difference per 8-bit channel value, share of differing channel values).
//   camera_bench [--repeat N] [--worlds DIR] [--poses FILE] [--sse2]
// --sse2: the current renderer with its SSE2 kernels even where the CPU has AVX2
// (cameraForceSse2; the speed of a CPU without AVX2, the same image).
// --poses: also renders every pose of FILE (lines "world north east depth roll pitch yaw time",
// '#' comments; e.g. test/under_ice_rov_poses.txt, a scenario's frames) with the reference and
// the current renderer and prints how far their images differ, and the largest difference
// between the current and the previous renderer's images (no timing).
// Poses: the under_ice camera views of the scenario (ROV-T at the inner face at 5 m and under
// the iceberg at 25 m, ROV-UNT at the outer face), the sonar_bench pass along the arc, and a
// wreck_site view with a textured seabed and meshes.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "hrov_common/angles.h"
#include "hrov_sim/camera_sim.h"

#ifndef HROV_SIM_WORLDS_DIR
#define HROV_SIM_WORLDS_DIR "worlds"
#endif

namespace {

struct View {
  const char* world;
  double n, e, d, yaw_deg;
};

double cpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 5;
  std::string dir = HROV_SIM_WORLDS_DIR, poses_file;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--repeat" && i + 1 < argc) {
        repeat = std::stoi(argv[++i]);
        if (repeat < 1 || repeat > 1000)
          throw std::invalid_argument("--repeat must be in [1, 1000], got " +
                                      std::to_string(repeat));
      } else if (a == "--worlds" && i + 1 < argc) {
        dir = argv[++i];
      } else if (a == "--poses" && i + 1 < argc) {
        poses_file = argv[++i];
      } else if (a == "--sse2") {
        hrov_sim::cameraForceSse2(true);
      } else {
        throw std::invalid_argument(
            "unknown argument '" + a +
            "' (camera_bench [--repeat N] [--worlds DIR] [--poses FILE] [--sse2])");
      }
    }
    const View views[] = {
        {"under_ice", 33.0, 0.0, 5.0, 0.0},      // ROV-T, inner face 12 m ahead
        {"under_ice", 38.0, 2.0, 25.0, 0.0},     // ROV-T after the dive: under the iceberg's bottom
        {"under_ice", 66.0, 4.0, 10.0, 180.0},   // ROV-UNT, outer face 11 m ahead
        {"under_ice", 10.0, 0.0, 10.0, 20.0},    // sonar_bench pass along the arc
        {"wreck_site", 48.0, 28.0, 26.0, 35.0},  // textured seabed, meshes
    };
    hrov_sim::CameraConfig one, two;
    one.threads = 1;
    two.threads = 2;
    const hrov_sim::CameraSimulator cam1(one), cam2(two);
    std::vector<double> t_ref, t_prev, t_one, t_two, c_ref, c_prev, c_one, c_two;
    double max_diff = 0, sum_diff = 0, n_vals = 0, n_diff = 0, max_prev = 0;
    std::printf(
        "camera_bench: %dx%d, %d repetitions per view, interleaved (reference, previous, new 1 "
        "thread, new 2 threads); new renderer's kernels: %s\n",
        one.width, one.height, repeat, hrov_sim::cameraUsesAvx2() ? "AVX2" : "SSE2");
    for (const View& v : views) {
      const hrov_sim::World w = hrov_sim::World::loadFile(dir + "/" + v.world + ".yaml");
      hrov_sim::VehiclePose p;
      p.position_ned = {v.n, v.e, v.d};
      p.yaw = v.yaw_deg * hrov::kDegToRad;
      std::vector<double> vr, vp, v1, v2;
      cv::Mat a, b, c, e;
      for (int k = 0; k < repeat; ++k) {
        auto t0 = std::chrono::steady_clock::now();
        double c0 = cpuMs();
        a = hrov_sim::renderCameraReference(one, w, p, 1.5, 7);
        vr.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
        c_ref.push_back(cpuMs() - c0);
        t0 = std::chrono::steady_clock::now();
        c0 = cpuMs();
        e = hrov_sim::renderCameraPrevious(one, w, p, 1.5, 7);
        vp.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
        c_prev.push_back(cpuMs() - c0);
        t0 = std::chrono::steady_clock::now();
        c0 = cpuMs();
        b = cam1.render(w, p, 1.5, 7);
        v1.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
        c_one.push_back(cpuMs() - c0);
        t0 = std::chrono::steady_clock::now();
        c0 = cpuMs();
        c = cam2.render(w, p, 1.5, 7);
        v2.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
        c_two.push_back(cpuMs() - c0);
      }
      if (a.size() != b.size() || a.type() != b.type())
        throw std::runtime_error("image sizes or types differ");
      if (cv::norm(b, c, cv::NORM_INF) != 0)
        throw std::runtime_error("1-thread and 2-thread images differ");
      max_prev = std::max(max_prev, cv::norm(b, e, cv::NORM_INF));
      cv::Mat d;
      cv::absdiff(a, b, d);
      double mx = 0;
      cv::minMaxLoc(d.reshape(1), nullptr, &mx);
      const double mean = cv::mean(d.reshape(1))[0];
      const double nz = cv::countNonZero(d.reshape(1));
      max_diff = std::max(max_diff, mx);
      sum_diff += mean * static_cast<double>(d.total() * 3);
      n_vals += static_cast<double>(d.total() * 3);
      n_diff += nz;
      std::printf(
          "camera_bench:   %-10s (%5.1f, %5.1f, %4.1f, yaw %5.1f): reference %6.1f ms, previous "
          "%6.1f ms, new %6.1f ms (%.2fx previous), 2 threads %6.1f ms (%.2fx previous); |diff| "
          "max %.0f mean %.4f, %.3f %% of values differ\n",
          v.world, v.n, v.e, v.d, v.yaw_deg, median(vr), median(vp), median(v1),
          median(vp) / median(v1), median(v2), median(vp) / median(v2), mx, mean,
          100.0 * nz / static_cast<double>(d.total() * 3));
      t_ref.insert(t_ref.end(), vr.begin(), vr.end());
      t_prev.insert(t_prev.end(), vp.begin(), vp.end());
      t_one.insert(t_one.end(), v1.begin(), v1.end());
      t_two.insert(t_two.end(), v2.begin(), v2.end());
    }
    std::printf(
        "camera_bench: all views, median wall ms/frame (%zu frames each): reference %.1f, "
        "previous %.1f, new 1 thread %.1f (%.2fx previous, %.2fx reference), new 2 threads %.1f "
        "(%.2fx previous, %.2fx reference)\n",
        t_ref.size(), median(t_ref), median(t_prev), median(t_one), median(t_prev) / median(t_one),
        median(t_ref) / median(t_one), median(t_two), median(t_prev) / median(t_two),
        median(t_ref) / median(t_two));
    std::printf(
        "camera_bench: all views, median CPU ms/frame: reference %.1f, previous %.1f, new 1 "
        "thread %.1f (%.2fx previous, %.2fx reference), new 2 threads %.1f (both threads)\n",
        median(c_ref), median(c_prev), median(c_one), median(c_prev) / median(c_one),
        median(c_ref) / median(c_one), median(c_two));
    std::printf(
        "camera_bench: images new vs reference: |diff| max %.0f mean %.4f grey levels, %.3f %% of "
        "channel values differ; new vs previous |diff| max %.0f; 1 and 2 threads identical\n",
        max_diff, sum_diff / n_vals, 100.0 * n_diff / n_vals, max_prev);
    if (!poses_file.empty()) {
      std::ifstream in(poses_file);
      if (!in) throw std::invalid_argument("--poses: cannot read " + poses_file);
      std::string line, world_name;
      hrov_sim::World w;
      double pmax = 0, psum = 0, pvals = 0, pdiff = 0, pprev = 0;
      int frames = 0, lineno = 0;
      while (std::getline(in, line)) {
        ++lineno;
        if (line.empty() || line[0] == '#') continue;
        std::istringstream ls(line);
        std::string name;
        hrov_sim::VehiclePose p;
        double n, e, d, t;
        if (!(ls >> name >> n >> e >> d >> p.roll >> p.pitch >> p.yaw >> t))
          throw std::invalid_argument(poses_file + ":" + std::to_string(lineno) +
                                      ": expected 'world north east depth roll pitch yaw time'");
        p.position_ned = {n, e, d};
        if (name != world_name) {
          w = hrov_sim::World::loadFile(dir + "/" + name + ".yaml");
          world_name = name;
        }
        const cv::Mat a = hrov_sim::renderCameraReference(one, w, p, t, 7 + lineno);
        const cv::Mat b = cam1.render(w, p, t, 7 + lineno);
        pprev = std::max(
            pprev,
            cv::norm(b, hrov_sim::renderCameraPrevious(one, w, p, t, 7 + lineno), cv::NORM_INF));
        cv::Mat diff;
        cv::absdiff(a, b, diff);
        double mx = 0;
        cv::minMaxLoc(diff.reshape(1), nullptr, &mx);
        pmax = std::max(pmax, mx);
        psum += cv::sum(diff.reshape(1))[0];
        pvals += static_cast<double>(diff.total() * 3);
        pdiff += cv::countNonZero(diff.reshape(1));
        ++frames;
      }
      std::printf(
          "camera_bench: %d frames of %s, new vs reference: |diff| max %.0f mean %.5f grey "
          "levels, %.4f %% of channel values differ; new vs previous |diff| max %.0f\n",
          frames, poses_file.c_str(), pmax, pvals > 0 ? psum / pvals : 0.0,
          pvals > 0 ? 100.0 * pdiff / pvals : 0.0, pprev);
    }
  } catch (const std::exception& e) {
    std::cerr << "camera_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
