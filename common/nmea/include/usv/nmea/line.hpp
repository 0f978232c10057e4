#pragma once
// The byte lines NMEA travels on (the boat in a box, the gpsd bridge): a pseudo-terminal made under a
// stable name (a symlink to /dev/pts/N, what a real boat's USB serial adapter would be),
// a serial device or pty opened raw, and UDP on 127.0.0.1.

#include <cstdint>
#include <string>

namespace usv::nmea {

/// Where NMEA orders travel: "udp:PORT" (127.0.0.1), "pty:LINK" (a pty made here and
/// linked at LINK; the boat box side) or a device path ("/dev/ttyUSB0", a pty's path).
struct LineSpec {
  enum class Kind { kUdp, kPty, kDevice };
  Kind kind = Kind::kUdp;
  std::uint16_t port = 0;
  std::string path;
};
/// Throws std::invalid_argument naming `flag` and the allowed forms.
LineSpec parseLineSpec(const std::string& text, const std::string& flag);

/// A pty whose slave end is linked at `link` (replacing an old link). The master end is
/// ours; the slave end is kept open too so that the master never reads EIO while the
/// reader (gpsd) reopens it.
class PseudoTerminal {
 public:
  explicit PseudoTerminal(const std::string& link);
  ~PseudoTerminal();
  PseudoTerminal(const PseudoTerminal&) = delete;
  PseudoTerminal& operator=(const PseudoTerminal&) = delete;
  int fd() const { return master_; }
  const std::string& slavePath() const { return slave_path_; }

 private:
  int master_ = -1;
  int slave_ = -1;
  std::string slave_path_;
  std::string link_;
};

/// A serial device or pty opened for writing and reading raw (no echo, no line editing),
/// at 38400 baud where the baud rate means anything.
int openRawDevice(const std::string& path);

/// A UDP socket bound to 127.0.0.1:port (port 0: any free one).
int bindUdpLoopback(std::uint16_t port);
/// Sends `bytes` to 127.0.0.1:port. False when the send failed.
bool sendUdpLoopback(int fd, std::uint16_t port, const std::string& bytes);

/// Writes all of `bytes` to `fd` (a pty or device). False on an error.
bool writeAll(int fd, const std::string& bytes);

/// UTC now: seconds of the day and the date, from CLOCK_REALTIME.
struct UtcNow {
  double seconds_of_day = 0.0;
  int day = 1;
  int month = 1;
  int year = 1970;
  std::int64_t unix_ns = 0;
};
UtcNow utcNow();
/// The same for a given time, ns since 1970-01-01 UTC.
UtcNow utcAt(std::int64_t unix_ns);

}  // namespace usv::nmea
