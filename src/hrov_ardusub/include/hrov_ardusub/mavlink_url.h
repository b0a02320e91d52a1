// mavlink_url: where the autopilot is, in MAVProxy's spelling.
//   udpin:HOST:PORT    listen on HOST:PORT, answer whoever sent last (BlueOS: udpin:0.0.0.0:14550)
//   udpout:HOST:PORT   send to HOST:PORT from an ephemeral port
//   tcp:HOST:PORT      connect to a TCP server (ArduSub SITL: tcp:127.0.0.1:5760)
//   tcpin:HOST:PORT    accept one TCP client (used by the loopback peer)
//   serial:DEVICE:BAUD e.g. serial:/dev/ttyACM0:115200
#pragma once
#include <string>

namespace hrov_ardusub {

struct MavlinkUrl {
  enum class Kind { UdpIn, UdpOut, Tcp, TcpIn, Serial };
  Kind kind = Kind::UdpIn;
  std::string host;    // IPv4 address (dotted quad) or "localhost"; empty for serial
  int port = 0;        // 0..65535 (0 only for *in: any free port, for tests)
  std::string device;  // serial device path
  int baud = 0;        // one of the standard termios rates
  std::string text;    // as given
};

// Throws std::invalid_argument naming the part that is wrong, its value and the bound.
MavlinkUrl parseMavlinkUrl(const std::string& url);

// The serial rates termios knows (and so the only ones accepted).
bool isStandardBaud(int baud);

}  // namespace hrov_ardusub
