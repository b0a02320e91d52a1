// Byte transports for MAVLink: UDP (in/out), TCP (client/server) and serial. Non-blocking
// writes; reads wait at most the given timeout. A TCP client that loses its server reconnects
// with backoff (1, 2, 4 .. 8 s); a TCP server accepts the next client.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "hrov_ardusub/mavlink_url.h"

namespace hrov_ardusub {

class Transport {
 public:
  virtual ~Transport() = default;
  // Up to n bytes into buf, waiting at most timeout_ms (0: no wait). 0 when nothing came.
  virtual size_t read(uint8_t* buf, size_t n, int timeout_ms) = 0;
  // Sends the bytes; false when they could not be sent (no peer yet, disconnected).
  virtual bool write(const uint8_t* buf, size_t n) = 0;
  virtual bool connected() const = 0;
  // The local port (UDP/TCP), e.g. after binding port 0; 0 for serial.
  virtual int localPort() const = 0;
  virtual std::string describe() const = 0;
};

// Opens the transport; throws std::runtime_error naming the url and the OS error.
std::unique_ptr<Transport> openTransport(const MavlinkUrl& url);

}  // namespace hrov_ardusub
