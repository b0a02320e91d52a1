#include "hrov_ardusub/mavlink_url.h"

#include <arpa/inet.h>

#include <cerrno>
#include <cstdlib>
#include <stdexcept>

namespace hrov_ardusub {
namespace {

[[noreturn]] void bad(const std::string& url, const std::string& why) {
  throw std::invalid_argument("mavlink_url '" + url + "': " + why);
}

long parseInt(const std::string& url, const std::string& what, const std::string& s, long lo,
              long hi) {
  if (s.empty()) bad(url, what + " is empty");
  for (char c : s)
    if (c < '0' || c > '9') bad(url, what + " '" + s + "' is not a whole number");
  errno = 0;
  const long v = std::strtol(s.c_str(), nullptr, 10);
  if (errno != 0 || v < lo || v > hi)
    bad(url,
        what + " " + s + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

}  // namespace

bool isStandardBaud(int baud) {
  static const int kRates[] = {1200,   2400,   4800,   9600,   19200,  38400,   57600,   115200,
                               230400, 460800, 500000, 576000, 921600, 1000000, 1500000, 2000000};
  for (int r : kRates)
    if (r == baud) return true;
  return false;
}

MavlinkUrl parseMavlinkUrl(const std::string& url) {
  MavlinkUrl u;
  u.text = url;
  const size_t c1 = url.find(':');
  if (c1 == std::string::npos)
    bad(url, "expected SCHEME:..., with SCHEME one of udpin, udpout, tcp, tcpin, serial");
  const std::string scheme = url.substr(0, c1);
  const size_t c2 = url.rfind(':');
  if (c2 == c1)
    bad(url, "expected " + scheme + ":" + (scheme == "serial" ? "DEVICE:BAUD" : "HOST:PORT"));
  const std::string a = url.substr(c1 + 1, c2 - c1 - 1);
  const std::string b = url.substr(c2 + 1);
  if (scheme == "serial") {
    u.kind = MavlinkUrl::Kind::Serial;
    if (a.empty() || a[0] != '/')
      bad(url, "serial device '" + a + "' must be an absolute path such as /dev/ttyACM0");
    u.device = a;
    u.baud = static_cast<int>(parseInt(url, "baud", b, 1, 4000000));
    if (!isStandardBaud(u.baud))
      bad(url, "baud " + b + " is not a standard serial rate (e.g. 57600, 115200, 921600)");
    return u;
  }
  if (scheme == "udpin")
    u.kind = MavlinkUrl::Kind::UdpIn;
  else if (scheme == "udpout")
    u.kind = MavlinkUrl::Kind::UdpOut;
  else if (scheme == "tcp")
    u.kind = MavlinkUrl::Kind::Tcp;
  else if (scheme == "tcpin")
    u.kind = MavlinkUrl::Kind::TcpIn;
  else
    bad(url, "unknown scheme '" + scheme + "' (udpin, udpout, tcp, tcpin, serial)");
  u.host = a == "localhost" ? "127.0.0.1" : a;
  in_addr addr{};
  if (inet_pton(AF_INET, u.host.c_str(), &addr) != 1)
    bad(url, "host '" + a + "' is not an IPv4 address");
  const bool listens = u.kind == MavlinkUrl::Kind::UdpIn || u.kind == MavlinkUrl::Kind::TcpIn;
  u.port = static_cast<int>(parseInt(url, "port", b, listens ? 0 : 1, 65535));
  return u;
}

}  // namespace hrov_ardusub
