// tether_bench: speed of the cable alone (no ROS), at dt = 1 ms, with the vehicle moving on a
// circle (radius 5 m, 0.5 m/s) around a point 40 m from the ship and the cable stepped by 20 ms
// vehicle steps, as in the simulator. Prints the median over several repetitions.
#include "cli_args.h"
#include "hrov_tether/tether_cable.h"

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
    "usage: tether_bench [--elements N] [--grading R] [--sag R] [--adaptive on|off] "
    "[--check-period S]\n"
    "                    [--remesh-ratio R] [--max-node-move M] [--dt S] "
    "[--seconds S] "
    "[--repetitions R]\n"
    "                    [--no-added-mass] [--ends pinned|clamped] [--strain engineering|green] "
    "[--json]\n"
    "       tether_bench --pull X0,Y0,Z0 --to X1,Y1,Z1 [--speed V] [--current UX,UY,UZ] [...]\n"
    "  simulates S seconds (default 20) of cable R times (default 5) at dt (default 1 ms) and "
    "prints\n"
    "  the median steps per second and real-time factor.\n"
    "  --pull: slow pull instead (moordyn_compare.py compares it with MoorDyn): static "
    "equilibrium\n"
    "  with the vehicle at X0 (NED m, yaw along the ship-to-vehicle bearing), then the vehicle "
    "moves\n"
    "  in a straight line to X1 at V m/s (default 0.1; the speed ramps up as (1 - cos) over the\n"
    "  first 5 s); prints CSV 't_s,fx_N,fy_N,fz_N' (force on the vehicle, NED) every 0.1 s.\n"
    "  --current: inflow U for --pull, m/s NED (default 0,0,0).\n";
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

// Distance travelled at t by the pull: speed V after a (1 - cos) ramp of kRamp seconds (smooth
// start, no jerk of the cable end). moordyn_compare.py::pull_distance is the same function.
constexpr double kRamp = 5.0;
void pullKinematics(double t, double V, double* s, double* v) {
  if (t < kRamp) {
    *s = V * (0.5 * t - kRamp / (2.0 * M_PI) * std::sin(M_PI * t / kRamp));
    *v = V * 0.5 * (1.0 - std::cos(M_PI * t / kRamp));
  } else {
    *s = V * (t - 0.5 * kRamp);
    *v = V;
  }
}

// The slow pull (see kUsage): returns the exit status.
int runPull(const hrov_tether::TetherParams& p, const Eigen::Vector3d& from,
            const Eigen::Vector3d& to, double V) {
  const double T = 0.02, dist = (to - from).norm();
  if (dist < 1e-6) usage("--pull and --to are the same point");
  const Eigen::Vector3d u = (to - from) / dist;
  const double bearing = std::atan2(from.y(), from.x());
  auto vehicleAt = [&](double t) {
    double s, v;
    pullKinematics(t, V, &s, &v);
    hrov_tether::VehicleState st;
    st.position_ned = from + std::min(s, dist) * u;
    st.velocity_ned = (s < dist ? v : 0.0) * u;
    st.yaw_rad = bearing;
    return st;
  };
  try {
    hrov_tether::TetherCable cable(p);
    const auto rep = cable.initialize(Eigen::Vector3d::Zero(), vehicleAt(0.0));
    if (!rep.converged) throw std::runtime_error("no static equilibrium at the start of the pull");
    std::printf("t_s,fx_N,fy_N,fz_N\n");
    const double duration = dist / V + 0.5 * kRamp;
    const int n = static_cast<int>(std::ceil(duration / T));
    for (int k = 0; k <= n; ++k) {
      if (k > 0) cable.step(vehicleAt(k * T), T);
      if (k % 5 == 0) {
        const Eigen::Vector3d f = cable.vehicleForceNed();
        std::printf("%.2f,%.6f,%.6f,%.6f\n", k * T, f.x(), f.y(), f.z());
      }
    }
  } catch (const std::exception& e) {
    return hrov_tether_cli::failure("tether_bench", e);
  }
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  hrov_tether::TetherParams p;
  double seconds = 20.0;
  int reps = 5;
  bool json = false, pull = false, have_to = false;
  Eigen::Vector3d pull_from = Eigen::Vector3d::Zero(), pull_to = Eigen::Vector3d::Zero();
  double pull_speed = 0.1;
  Eigen::Vector3d current = Eigen::Vector3d::Zero();
  const Eigen::Vector3d pos_lo(-25000.0, -25000.0, -100.0), pos_hi(25000.0, 25000.0, 11000.0);
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto val = [&]() -> const char* {
      if (i + 1 >= argc) usage(a + " needs a value");
      return argv[++i];
    };
    namespace cli = hrov_tether_cli;
    if (a == "--elements")
      p.elements = cli::integer(val(), a, 1, 1000, usage);
    else if (a == "--grading")
      p.element_grading = cli::number(val(), a, 1.0, 100.0, "", usage);
    else if (a == "--sag")
      p.sag_refinement = cli::number(val(), a, 1.0, 100.0, "", usage);
    else if (a == "--adaptive") {
      const std::string m = val();
      if (m != "on" && m != "off") usage("--adaptive must be on or off, got '" + m + "'");
      p.adaptive_mesh = m == "on";
    } else if (a == "--check-period") {
      p.adaptive_check_period_s = cli::number(val(), a, 0.0, 3600.0, "s", usage);
    } else if (a == "--remesh-ratio") {
      p.adaptive_remesh_ratio = cli::number(val(), a, 1.0, 100.0, "", usage);
    } else if (a == "--max-node-move") {
      p.adaptive_max_node_move_m = cli::number(val(), a, 1e-3, 1e4, "m", usage);
    } else if (a == "--dt")
      p.dt_s = cli::number(val(), a, 1e-6, 0.1, "s", usage);
    else if (a == "--seconds")
      seconds = cli::number(val(), a, 0.02, 3600.0, "s", usage);
    else if (a == "--repetitions")
      reps = cli::integer(val(), a, 1, 1000, usage);
    else if (a == "--pull") {
      pull_from = cli::vec3(val(), a, pos_lo, pos_hi, "m", usage);
      pull = true;
    } else if (a == "--to") {
      pull_to = cli::vec3(val(), a, pos_lo, pos_hi, "m", usage);
      have_to = true;
    } else if (a == "--speed")
      pull_speed = cli::number(val(), a, 1e-3, 2.0, "m/s", usage);
    else if (a == "--current")
      current = cli::vec3(val(), a, Eigen::Vector3d::Constant(-10.0),
                          Eigen::Vector3d::Constant(10.0), "m/s", usage);
    else if (a == "--no-added-mass")
      p.added_mass_coefficient = 0.0;
    else if (a == "--ends") {
      const std::string m = val();
      if (!hrov_tether::parseEndCondition(m, &p.end_condition))
        usage("--ends must be pinned or clamped, got '" + m + "'");
    } else if (a == "--strain") {
      const std::string m = val();
      if (!hrov_tether::parseAxialStrain(m, &p.axial_strain))
        usage("--strain must be engineering or green, got '" + m + "'");
    } else if (a == "--json")
      json = true;
    else if (a == "-h" || a == "--help") {
      std::cout << kUsage;
      return 0;
    } else
      usage("unknown argument '" + a + "'");
  }
  if (seconds <= 0 || reps < 1) usage("--seconds must be > 0 and --repetitions >= 1");
  try {
    p.validate();
  } catch (const std::exception& e) {
    usage(e.what());
  }
  if (pull != have_to) usage("--pull and --to go together");
  if (pull) {
    p.inflow_m_s = current;
    try {
      p.validate();
    } catch (const std::exception& e) {
      usage(e.what());
    }
    return runPull(p, pull_from, pull_to, pull_speed);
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
  int remeshes = 0;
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
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      cpu_per_sim.push_back((threadCpuSeconds() - c0) / (n * T));
      remeshes = cable.runTimeRemeshes();
      if (!cable.isFinite()) {
        std::cerr << "tether_bench: cable state became non-finite\n";
        return 1;
      }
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
    std::printf(
        "{\"elements\": %d, \"element_grading\": %.4g, \"dt_s\": %g, \"steps_per_s\": %.1f, "
        "\"real_time_factor\": %.2f, "
        "\"wall_s_per_sim_s\": %.6f, \"min_steps_per_s\": %.1f, \"max_steps_per_s\": %.1f, "
        "\"max_force_N\": %.4f, \"cpu_s_per_sim_s\": %.6f, \"adaptive_mesh\": %s, "
        "\"run_time_remeshes\": %d}\n",
        p.elements, p.element_grading, p.dt_s, med, rtf, 1.0 / rtf, rates.front(), rates.back(),
        fmax, cpu_med, p.adaptive_mesh ? "true" : "false", remeshes);
  } else {
    std::printf(
        "elements %d (grading %.3g), dt %.4g s, added mass Ca %.2f, %d x %.1f s simulated\n",
        p.elements, p.element_grading, p.dt_s, p.added_mass_coefficient, reps, seconds);
    std::printf(
        "median %.0f steps/s (min %.0f, max %.0f) -> real-time factor %.1f (%.3f ms wall per "
        "simulated s)\n",
        med, rates.front(), rates.back(), rtf, 1000.0 / rtf);
    std::printf("CPU time: %.3f ms per simulated s (median)\n", 1e3 * cpu_med);
    std::printf("max |F| at the vehicle during the run: %.3f N\n", fmax);
    if (p.adaptive_mesh) std::printf("adaptive mesh: moved %d times at run time\n", remeshes);
  }
  return 0;
}
