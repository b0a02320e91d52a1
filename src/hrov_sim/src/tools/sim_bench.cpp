// Real-time factor of the simulator core alone (dynamics + thrusters + current + sensors),
// median of several repetitions of 600 simulated seconds.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "hrov_sim/simulator.h"

int main() {
  using namespace hrov_sim;
  std::vector<double> rtf;
  for (int rep = 0; rep < 5; ++rep) {
    SimConfig c;
    c.current.gm_sigma = 0.05;
    World w;
    w.seabed_depth = 40;
    Simulator sim(c, w);
    std::vector<double> rpm(8, 1500.0);
    const auto t0 = std::chrono::steady_clock::now();
    const int steps = 60000;  // 600 s at 100 Hz
    double sink = 0;
    for (int i = 0; i < steps; ++i) {
      if (i % 5 == 0) {
        sim.commandRpm(rpm, sim.time());
        sink += sim.sensors().depth(sim.state()) + sim.sensors().ahrs(sim.state()).yaw +
                sim.sensors().dvl(sim.state(), w.seabed_depth).u;
      }
      sim.step();
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rtf.push_back(sim.time() / wall);
    if (sink == 12345.678) std::printf(" ");
  }
  std::sort(rtf.begin(), rtf.end());
  std::printf("sim_core_rtf_median %.0f (min %.0f, max %.0f, 5 x 600 s at 100 Hz)\n", rtf[2],
              rtf[0], rtf[4]);
  return 0;
}
