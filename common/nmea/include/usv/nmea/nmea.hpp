#pragma once
// NMEA 0183 sentences of a boat's fix and of the steering orders to its autopilot
// (docs/bridges.md "NMEA sentences"): the checksum, a strict parser that refuses what
// does not check and counts why, and generators.
//
//   GGA  fix: UTC time, latitude, longitude, quality (0 = no fix), satellites, HDOP
//   RMC  fix: UTC time, status (A valid / V void), position, speed and course over ground, date
//   HDT  true heading
//   HSC  heading to steer (true) — the order of the heading
//   PUSVT  proprietary speed order of this project: speed through the water to hold (m/s),
//        mode A (underway) or S (stop, with a reason), and the UTC time of the fix the
//        order was computed from (lets the receiver measure the fix-to-order latency)

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace usv::nmea {

/// NMEA 0183's own limit: 82 characters from '$' to the line feed.
inline constexpr std::size_t kMaxSentenceLength = 82;

/// XOR of every character between '$' and '*'.
std::uint8_t checksum(std::string_view body);
/// "$" + body + "*HH\r\n".
std::string frame(std::string_view body);

/// Why a line was refused.
enum class Rejection {
  kNotASentence,    // no '$' at the start, or characters outside printable ASCII
  kTooLong,         // longer than kMaxSentenceLength
  kNoChecksum,      // no "*HH" at the end (a truncated sentence loses it)
  kBadChecksum,     // the checksum does not match
  kTruncated,       // fewer fields than the sentence type has, or an empty required field
  kMalformedField,  // a field that is not a number / letter of the expected form
  kAbsurdValue,     // a number outside its physical range (latitude 91, hour 25, ...)
  kUnknownType,     // a well-formed sentence of a type this library does not read
};
inline constexpr std::size_t kRejectionKinds = 8;
const char* toString(Rejection r);

/// UTC time of day, seconds since midnight [0, 86400).
struct UtcTime {
  double seconds_of_day = 0.0;
};

struct Gga {
  UtcTime utc;
  double lat_deg = 0.0;  // WGS84, north positive
  double lon_deg = 0.0;  // WGS84, east positive
  int quality = 0;       // 0 no fix, 1 GPS, 2 DGPS, 4 RTK fixed, 5 RTK float, ... up to 8
  int satellites = 0;
  double hdop = 0.0;
  double altitude_m = 0.0;
};

struct Date {
  int day = 1;
  int month = 1;
  int year = 2000;  // four digits (RMC carries two: 80..99 -> 19xx, else 20xx)
};

struct Rmc {
  UtcTime utc;
  bool valid = false;  // status A (true) or V (void: no fix)
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double speed_knots = 0.0;  // speed over ground
  double course_deg = 0.0;   // course over ground, true, [0, 360)
  Date date;
};

struct Hdt {
  double heading_deg = 0.0;  // true heading, clockwise from north, [0, 360)
};

struct Hsc {
  double heading_deg = 0.0;  // heading to steer, true, [0, 360)
};

struct SpeedOrder {
  double speed_mps = 0.0;          // speed to hold through the water, [0, kMaxSpeedOrder_mps]
  bool stop = false;               // mode S: stop the boat (speed 0), `reason` says why
  std::string reason;              // [a-z0-9-]*, at most 24 characters; empty when underway
  std::optional<UtcTime> fix_utc;  // the fix the order answers, when known
};
/// A speed order above this is absurd for any boat this project steers (about 58 knots).
inline constexpr double kMaxSpeedOrder_mps = 30.0;

using Message = std::variant<Gga, Rmc, Hdt, Hsc, SpeedOrder>;

struct ParseResult {
  std::optional<Message> message;
  std::optional<Rejection> rejection;  // set exactly when message is empty
  std::string detail;                  // what was wrong, for the log
};

/// Parses one line (with or without the trailing CR LF). Talker ids are not checked.
ParseResult parse(std::string_view line);

/// Sentences, each framed with checksum and CR LF. `talker` is two letters ("GP", "II").
std::string toSentence(const Gga& m, std::string_view talker = "GP");
std::string toSentence(const Rmc& m, std::string_view talker = "GP");
// HDT from a GNSS compass: talker GP (gpsd 3.22 does not read the gyro talker HE).
std::string toSentence(const Hdt& m, std::string_view talker = "GP");
std::string toSentence(const Hsc& m, std::string_view talker = "II");
std::string toSentence(const SpeedOrder& m);

/// What a stream reader accepted and refused, by kind.
struct Counters {
  std::uint64_t accepted = 0;
  std::array<std::uint64_t, kRejectionKinds> rejected{};
  std::uint64_t totalRejected() const;
  std::uint64_t rejectedOf(Rejection r) const { return rejected[static_cast<std::size_t>(r)]; }
  /// "accepted=N bad_checksum=M ..." (every kind, zeros too).
  std::string summary() const;
};

/// Splits a byte stream (a serial line, a pty, UDP datagrams) into lines and parses each.
/// A line longer than the NMEA limit is dropped up to its end (counted kTooLong); bytes
/// before a '$' are skipped as line noise (counted kNotASentence once per line).
class StreamReader {
 public:
  /// Feeds bytes; returns the messages completed by them, in order.
  std::vector<Message> feed(std::string_view bytes);
  /// Feeds one whole datagram (a UDP packet holds one or more complete lines; a last line
  /// without its line feed is parsed too: a datagram cannot be continued).
  std::vector<Message> feedDatagram(std::string_view datagram);
  const Counters& counters() const { return counters_; }
  /// The last rejection's detail, for a log line.
  const std::string& lastRejection() const { return last_rejection_; }

 private:
  void line(std::string_view text, std::vector<Message>& out);
  Counters counters_;
  std::string pending_;
  bool overflowed_ = false;
  std::string last_rejection_;
};

/// Conversions between the nautical angles of NMEA (degrees clockwise from north) and the
/// project's frame (radians counter-clockwise from the x axis, x east).
double headingDegFromYaw(double yaw_rad);
double yawFromHeadingDeg(double heading_deg);

}  // namespace usv::nmea
