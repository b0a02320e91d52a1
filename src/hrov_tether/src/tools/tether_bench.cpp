// tether_bench: speed of the cable alone (no ROS), at dt = 1 ms, with the vehicle moving on a
// circle (radius 5 m, 0.5 m/s) around a point 40 m from the ship and the cable stepped by 20 ms
// vehicle steps, as in the simulator. Prints the median over several repetitions.
#include "hrov_tether/tether_cable.h"
#include "cli_args.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <string>
#include <vector>

namespace {
const char* kUsage =
    "usage: tether_bench [--elements N] [--grading R] [--sag R] [--dt S] [--seconds S] [--repetitions R]\n"
    "                    [--no-added-mass] [--json]\n"
    "  simulates S seconds (default 20) of cable R times (default 5) at dt (default 1 ms) and prints\n"
    "  the median steps per second and real-time factor\n";
[[noreturn]] void usage(const std::string& why) {
  std::cerr << "tether_bench: " << why << "\n" << kUsage;
  std::exit(2);
}
// CPU time of this thread (s): unlike the wall clock it does not count the time the process is
// descheduled, which dominates on a loaded shared machine.
double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}
}  // namespace

int main(int argc, char** argv) {
  hrov_tether::TetherParams p;
  double seconds = 20.0;
  int reps = 5;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto val = [&]() -> const char* { if (i + 1 >= argc) usage(a + " needs a value"); return argv[++i]; };
    namespace cli = hrov_tether_cli;
    if (a == "--elements") p.elements = cli::integer(val(), a, 1, 1000, usage);
    else if (a == "--grading") p.element_grading = cli::number(val(), a, 1.0, 100.0, "", usage);
    else if (a == "--sag") p.sag_refinement = cli::number(val(), a, 1.0, 100.0, "", usage);
    else if (a == "--dt") p.dt_s = cli::number(val(), a, 1e-6, 0.1, "s", usage);
    else if (a == "--seconds") seconds = cli::number(val(), a, 0.02, 3600.0, "s", usage);
    else if (a == "--repetitions") reps = cli::integer(val(), a, 1, 1000, usage);
    else if (a == "--no-added-mass") p.added_mass_coefficient = 0.0;
    else if (a == "--ends") {
      const std::string m = val();
      if (!hrov_tether::parseEndCondition(m, &p.end_condition)) usage("--ends must be pinned or clamped, got '" + m + "'");
    }
    else if (a == "--strain") {
      const std::string m = val();
      if (!hrov_tether::parseAxialStrain(m, &p.axial_strain)) usage("--strain must be engineering or green, got '" + m + "'");
    }
    else if (a == "--json") json = true;
    else if (a == "-h" || a == "--help") { std::cout << kUsage; return 0; }
    else usage("unknown argument '" + a + "'");
  }
  if (seconds <= 0 || reps < 1) usage("--seconds must be > 0 and --repetitions >= 1");
  try {
    p.validate();
  } catch (const std::exception& e) {
    usage(e.what());
  }
  const double T = 0.02, R = 5.0, speed = 0.5, w = speed / R;
  const Eigen::Vector3d ship(0, 0, 0), centre(0.0, 34.64, 20.0);  // 40 m from the ship
  auto vehicleAt = [&](double t) {
    hrov_tether::VehicleState v;
    v.position_ned = centre + R * Eigen::Vector3d(std::cos(w * t), std::sin(w * t), 0.0);
    v.velocity_ned = speed * Eigen::Vector3d(-std::sin(w * t), std::cos(w * t), 0.0);
    v.yaw_rad = w * t + M_PI / 2;
    v.yaw_rate_rad_s = w;
    return v;
  };
  std::vector<double> rates, cpu_per_sim;
  double fmax = 0.0;
  try {
    for (int r = 0; r < reps; ++r) {
      hrov_tether::TetherCable cable(p);
      cable.initialize(ship, vehicleAt(0.0));
      const int n = static_cast<int>(std::round(seconds / T));
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = threadCpuSeconds();
      for (int k = 1; k <= n; ++k) {
        cable.step(vehicleAt(k * T), T);
        fmax = std::max(fmax, cable.vehicleForceNed().norm());
      }
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      cpu_per_sim.push_back((threadCpuSeconds() - c0) / (n * T));
      if (!cable.isFinite()) { std::cerr << "tether_bench: cable state became non-finite\n"; return 1; }
      rates.push_back(n * T / p.dt_s / wall);
    }
  } catch (const std::exception& e) {
    std::cerr << "tether_bench: " << e.what() << "\n";
    return 1;
  }
  std::sort(rates.begin(), rates.end());
  std::sort(cpu_per_sim.begin(), cpu_per_sim.end());
  const double cpu_med = cpu_per_sim[cpu_per_sim.size() / 2];
  const double med = rates[rates.size() / 2];
  const double rtf = med * p.dt_s;
  if (json) {
    std::printf("{\"elements\": %d, \"element_grading\": %.4g, \"dt_s\": %g, \"steps_per_s\": %.1f, \"real_time_factor\": %.2f, "
                "\"wall_s_per_sim_s\": %.6f, \"min_steps_per_s\": %.1f, \"max_steps_per_s\": %.1f, "
                "\"max_force_N\": %.4f, \"cpu_s_per_sim_s\": %.6f}\n", p.elements, p.element_grading, p.dt_s, med, rtf, 1.0 / rtf, rates.front(), rates.back(), fmax, cpu_med);
  } else {
    std::printf("elements %d (grading %.3g), dt %.4g s, added mass Ca %.2f, %d x %.1f s simulated\n", p.elements,
                p.element_grading, p.dt_s,
                p.added_mass_coefficient, reps, seconds);
    std::printf("median %.0f steps/s (min %.0f, max %.0f) -> real-time factor %.1f (%.3f ms wall per simulated s)\n",
                med, rates.front(), rates.back(), rtf, 1000.0 / rtf);
    std::printf("CPU time: %.3f ms per simulated s (median)\n", 1e3 * cpu_med);
    std::printf("max |F| at the vehicle during the run: %.3f N\n", fmax);
  }
  return 0;
}
