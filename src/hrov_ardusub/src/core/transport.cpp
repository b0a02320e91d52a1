#include "hrov_ardusub/transport.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

namespace hrov_ardusub {
namespace {

double monotonicNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

[[noreturn]] void osError(const MavlinkUrl& u, const std::string& what) {
  throw std::runtime_error("mavlink_url '" + u.text + "': " + what + ": " + std::strerror(errno));
}

sockaddr_in toAddr(const std::string& host, int port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  inet_pton(AF_INET, host.c_str(), &a.sin_addr);
  return a;
}

int boundPort(int fd) {
  sockaddr_in a{};
  socklen_t len = sizeof(a);
  if (getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) return 0;
  return ntohs(a.sin_port);
}

bool waitReadable(int fd, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  return poll(&p, 1, timeout_ms) > 0 && (p.revents & (POLLIN | POLLHUP | POLLERR));
}

class UdpTransport : public Transport {
 public:
  explicit UdpTransport(const MavlinkUrl& u) : url_(u) {
    fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd_ < 0) osError(u, "socket");
    if (u.kind == MavlinkUrl::Kind::UdpIn) {
      const int one = 1;
      setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
      const sockaddr_in a = toAddr(u.host, u.port);
      if (bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof(a)) != 0) {
        close(fd_);
        osError(u, "bind " + u.host + ":" + std::to_string(u.port));
      }
    } else {
      peer_ = toAddr(u.host, u.port);
      have_peer_ = true;
    }
  }
  ~UdpTransport() override { close(fd_); }
  size_t read(uint8_t* buf, size_t n, int timeout_ms) override {
    if (timeout_ms > 0 && !waitReadable(fd_, timeout_ms)) return 0;
    sockaddr_in from{};
    socklen_t len = sizeof(from);
    const ssize_t r = recvfrom(fd_, buf, n, 0, reinterpret_cast<sockaddr*>(&from), &len);
    if (r <= 0) return 0;
    if (url_.kind == MavlinkUrl::Kind::UdpIn) {  // answer whoever sent last
      peer_ = from;
      have_peer_ = true;
    }
    return static_cast<size_t>(r);
  }
  bool write(const uint8_t* buf, size_t n) override {
    if (!have_peer_) return false;
    return sendto(fd_, buf, n, 0, reinterpret_cast<const sockaddr*>(&peer_), sizeof(peer_)) ==
           static_cast<ssize_t>(n);
  }
  bool connected() const override { return have_peer_; }
  int localPort() const override { return boundPort(fd_); }
  std::string describe() const override { return url_.text; }

 private:
  MavlinkUrl url_;
  int fd_ = -1;
  sockaddr_in peer_{};
  bool have_peer_ = false;
};

// TCP client (reconnects with backoff) or server (one client at a time).
class TcpTransport : public Transport {
 public:
  explicit TcpTransport(const MavlinkUrl& u) : url_(u) {
    if (u.kind == MavlinkUrl::Kind::TcpIn) {
      listen_fd_ = socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
      if (listen_fd_ < 0) osError(u, "socket");
      const int one = 1;
      setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
      const sockaddr_in a = toAddr(u.host, u.port);
      if (bind(listen_fd_, reinterpret_cast<const sockaddr*>(&a), sizeof(a)) != 0 ||
          listen(listen_fd_, 1) != 0) {
        close(listen_fd_);
        osError(u, "listen on " + u.host + ":" + std::to_string(u.port));
      }
    } else {
      tryConnect();
    }
  }
  ~TcpTransport() override {
    if (fd_ >= 0) close(fd_);
    if (listen_fd_ >= 0) close(listen_fd_);
  }
  size_t read(uint8_t* buf, size_t n, int timeout_ms) override {
    if (fd_ < 0) {
      if (listen_fd_ >= 0) {
        if (timeout_ms > 0 && !waitReadable(listen_fd_, timeout_ms)) return 0;
        fd_ = accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (fd_ >= 0) setNoDelay();
        return 0;
      }
      if (monotonicNow() >= next_attempt_) tryConnect();
      if (fd_ < 0) return 0;
    }
    if (connecting_) {
      pollfd p{fd_, POLLOUT, 0};
      if (poll(&p, 1, timeout_ms) <= 0) return 0;
      int err = 0;
      socklen_t len = sizeof(err);
      getsockopt(fd_, SOL_SOCKET, SO_ERROR, &err, &len);
      if (err != 0) {
        drop();
        return 0;
      }
      connecting_ = false;
      backoff_ = 1.0;
    }
    if (timeout_ms > 0 && !waitReadable(fd_, timeout_ms)) return 0;
    const ssize_t r = recv(fd_, buf, n, 0);
    if (r == 0 || (r < 0 && errno != EAGAIN && errno != EWOULDBLOCK)) {
      drop();
      return 0;
    }
    return r > 0 ? static_cast<size_t>(r) : 0;
  }
  bool write(const uint8_t* buf, size_t n) override {
    if (fd_ < 0 || connecting_) return false;
    const ssize_t r = send(fd_, buf, n, MSG_NOSIGNAL);
    if (r < 0 && errno != EAGAIN && errno != EWOULDBLOCK) drop();
    return r == static_cast<ssize_t>(n);
  }
  bool connected() const override { return fd_ >= 0 && !connecting_; }
  int localPort() const override { return boundPort(listen_fd_ >= 0 ? listen_fd_ : fd_); }
  std::string describe() const override { return url_.text; }

 private:
  void setNoDelay() {
    const int one = 1;
    setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
  }
  void tryConnect() {
    fd_ = socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd_ < 0) osError(url_, "socket");
    setNoDelay();
    const sockaddr_in a = toAddr(url_.host, url_.port);
    const int r = connect(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof(a));
    if (r == 0) {
      connecting_ = false;
    } else if (errno == EINPROGRESS) {
      connecting_ = true;
    } else {
      drop();
    }
  }
  void drop() {
    if (fd_ >= 0) close(fd_);
    fd_ = -1;
    connecting_ = false;
    if (listen_fd_ < 0) {
      next_attempt_ = monotonicNow() + backoff_;
      backoff_ = std::min(8.0, backoff_ * 2.0);
    }
  }
  MavlinkUrl url_;
  int fd_ = -1;
  int listen_fd_ = -1;
  bool connecting_ = false;
  double next_attempt_ = 0.0;
  double backoff_ = 1.0;
};

speed_t termiosSpeed(int baud) {
  switch (baud) {
    case 1200:
      return B1200;
    case 2400:
      return B2400;
    case 4800:
      return B4800;
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 500000:
      return B500000;
    case 576000:
      return B576000;
    case 921600:
      return B921600;
    case 1000000:
      return B1000000;
    case 1500000:
      return B1500000;
    default:
      return B2000000;  // parseMavlinkUrl admits only the rates above and this one
  }
}

class SerialTransport : public Transport {
 public:
  explicit SerialTransport(const MavlinkUrl& u) : url_(u) {
    fd_ = open(u.device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) osError(u, "open " + u.device);
    termios t{};
    if (tcgetattr(fd_, &t) != 0) {
      close(fd_);
      osError(u, "tcgetattr " + u.device);
    }
    cfmakeraw(&t);
    cfsetispeed(&t, termiosSpeed(u.baud));
    cfsetospeed(&t, termiosSpeed(u.baud));
    t.c_cflag |= CLOCAL | CREAD;
    if (tcsetattr(fd_, TCSANOW, &t) != 0) {
      close(fd_);
      osError(u, "tcsetattr " + u.device);
    }
  }
  ~SerialTransport() override { close(fd_); }
  size_t read(uint8_t* buf, size_t n, int timeout_ms) override {
    if (timeout_ms > 0 && !waitReadable(fd_, timeout_ms)) return 0;
    const ssize_t r = ::read(fd_, buf, n);
    return r > 0 ? static_cast<size_t>(r) : 0;
  }
  bool write(const uint8_t* buf, size_t n) override {
    return ::write(fd_, buf, n) == static_cast<ssize_t>(n);
  }
  bool connected() const override { return true; }
  int localPort() const override { return 0; }
  std::string describe() const override { return url_.text; }

 private:
  MavlinkUrl url_;
  int fd_ = -1;
};

}  // namespace

std::unique_ptr<Transport> openTransport(const MavlinkUrl& url) {
  switch (url.kind) {
    case MavlinkUrl::Kind::UdpIn:
    case MavlinkUrl::Kind::UdpOut:
      return std::make_unique<UdpTransport>(url);
    case MavlinkUrl::Kind::Tcp:
    case MavlinkUrl::Kind::TcpIn:
      return std::make_unique<TcpTransport>(url);
    case MavlinkUrl::Kind::Serial:
      return std::make_unique<SerialTransport>(url);
  }
  throw std::invalid_argument("mavlink_url '" + url.text + "': unknown kind");
}

}  // namespace hrov_ardusub
