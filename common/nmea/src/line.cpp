#include "usv/nmea/line.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <stdexcept>

namespace usv::nmea {
namespace {

std::runtime_error systemError(const std::string& what) {
  return std::runtime_error(what + ": " + std::strerror(errno));
}

void makeRaw(int fd) {
  termios t{};
  if (tcgetattr(fd, &t) != 0) return;  // a pipe or socket: nothing to set
  cfmakeraw(&t);
  cfsetispeed(&t, B38400);
  cfsetospeed(&t, B38400);
  tcsetattr(fd, TCSANOW, &t);
}

sockaddr_in loopback(std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return a;
}

}  // namespace

LineSpec parseLineSpec(const std::string& text, const std::string& flag) {
  LineSpec spec;
  const std::string forms = " (udp:PORT on 127.0.0.1, pty:LINK, or a device path such as /dev/ttyUSB0)";
  if (text.rfind("udp:", 0) == 0) {
    const std::string port = text.substr(4);
    char* end = nullptr;
    const long value = std::strtol(port.c_str(), &end, 10);
    if (port.empty() || *end != '\0' || value < 1 || value > 65535) {
      throw std::invalid_argument(flag + " '" + text + "': the port must be 1..65535" + forms);
    }
    spec.kind = LineSpec::Kind::kUdp;
    spec.port = static_cast<std::uint16_t>(value);
  } else if (text.rfind("pty:", 0) == 0 && text.size() > 4) {
    spec.kind = LineSpec::Kind::kPty;
    spec.path = text.substr(4);
  } else if (!text.empty() && text[0] == '/') {
    spec.kind = LineSpec::Kind::kDevice;
    spec.path = text;
  } else {
    throw std::invalid_argument(flag + " '" + text + "' is not a line" + forms);
  }
  return spec;
}

PseudoTerminal::PseudoTerminal(const std::string& link) : link_(link) {
  master_ = posix_openpt(O_RDWR | O_NOCTTY);
  if (master_ < 0) throw systemError("posix_openpt");
  if (grantpt(master_) != 0 || unlockpt(master_) != 0) throw systemError("grantpt/unlockpt");
  const char* name = ptsname(master_);
  if (name == nullptr) throw systemError("ptsname");
  slave_path_ = name;
  slave_ = open(slave_path_.c_str(), O_RDWR | O_NOCTTY);
  if (slave_ < 0) throw systemError("open " + slave_path_);
  // No echo: what we write must not come back to us, nor our reader's writes to it.
  makeRaw(slave_);
  fcntl(master_, F_SETFL, fcntl(master_, F_GETFL) | O_NONBLOCK);
  unlink(link_.c_str());
  if (symlink(slave_path_.c_str(), link_.c_str()) != 0) throw systemError("symlink " + link_ + " -> " + slave_path_);
}

PseudoTerminal::~PseudoTerminal() {
  unlink(link_.c_str());
  if (slave_ >= 0) close(slave_);
  if (master_ >= 0) close(master_);
}

int openRawDevice(const std::string& path) {
  const int fd = open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) throw systemError("open " + path);
  makeRaw(fd);
  return fd;
}

int bindUdpLoopback(std::uint16_t port) {
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
  if (fd < 0) throw systemError("socket");
  const sockaddr_in a = loopback(port);
  if (bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    const std::runtime_error e = systemError("bind 127.0.0.1:" + std::to_string(port));
    close(fd);
    throw e;
  }
  return fd;
}

bool sendUdpLoopback(int fd, std::uint16_t port, const std::string& bytes) {
  const sockaddr_in a = loopback(port);
  return sendto(fd, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&a), sizeof a) ==
         static_cast<ssize_t>(bytes.size());
}

bool writeAll(int fd, const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;  // EAGAIN: the reader is not draining the line; this burst is lost
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

UtcNow utcNow() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return utcAt(static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec);
}

UtcNow utcAt(std::int64_t unix_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(unix_ns / 1000000000LL);
  ts.tv_nsec = static_cast<long>(unix_ns % 1000000000LL);
  tm parts{};
  gmtime_r(&ts.tv_sec, &parts);
  UtcNow now;
  now.seconds_of_day =
      parts.tm_hour * 3600.0 + parts.tm_min * 60.0 + parts.tm_sec + static_cast<double>(ts.tv_nsec) * 1e-9;
  now.day = parts.tm_mday;
  now.month = parts.tm_mon + 1;
  now.year = parts.tm_year + 1900;
  now.unix_ns = static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
  return now;
}

}  // namespace usv::nmea
