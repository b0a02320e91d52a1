// fake_ardusub URL [CUSTOM_MODE]: the loopback ArduSub peer as a process (rostest, and a dry
// run of the node without a vehicle), starting in ArduSub mode CUSTOM_MODE (default 19,
// MANUAL). Streams ATTITUDE (20 Hz) and SCALED_PRESSURE2 (10 Hz: the surface for 3 s after the
// client connects, then 2 m of sea water) until SIGINT/SIGTERM, then serves until the client
// has gone.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "fake_ardusub.h"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: fake_ardusub URL [CUSTOM_MODE] (e.g. tcpin:127.0.0.1:5760 2)\n");
    return 2;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    hrov_ardusub::FakeArduSub peer(argv[1]);
    if (argc > 2) {
      char* end = nullptr;
      const long m = std::strtol(argv[2], &end, 10);
      if (*end != '\0' || m < 0 || m > 255)
        throw std::invalid_argument(std::string("CUSTOM_MODE '") + argv[2] +
                                    "' is not a number in [0, 255]");
      peer.custom_mode = uint32_t(m);
    }
    const double t0 = hrov_ardusub::FakeArduSub::now();
    double next_att = t0, next_press = t0, t_client = -1;
    while (!g_stop) {
      peer.spinOnce(5);
      const double t = hrov_ardusub::FakeArduSub::now();
      const uint32_t boot_ms = uint32_t((t - t0) * 1000.0);
      if (t >= next_att) {
        peer.sendAttitude(boot_ms, 0.1f, -0.05f, 1.0f, 0.0f, 0.0f, 0.02f);
        next_att += 0.05;
      }
      // The surface for 3 s from the client's connection (its calibration window, however late
      // a loaded machine starts it), then 2 m.
      if (t_client < 0 && peer.link().transport().connected()) t_client = t;
      if (t >= next_press) {
        const bool surface = t_client < 0 || t - t_client < 3.0;
        peer.sendPressure2(boot_ms,
                           float(surface ? 1070.0 : 1070.0 + 1025.0 * 9.80665 * 2.0 / 100.0));
        next_press += 0.1;
      }
    }
    // Like a vehicle, stay for the client's shutdown (neutral, disarm, parameters back): roslaunch
    // signals every process at once. Until the client has gone, at most 8 s.
    const double until = hrov_ardusub::FakeArduSub::now() + 8.0;
    while (peer.link().transport().connected() && hrov_ardusub::FakeArduSub::now() < until)
      peer.spinOnce(5);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fake_ardusub: %s\n", e.what());
    return 1;
  }
  return 0;
}
