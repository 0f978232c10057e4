#include "usv/nmea/nmea.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace usv::nmea {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Fields {
  std::string talker;  // two letters; empty for proprietary sentences
  std::string type;    // "GGA", ... or the proprietary "PUSVT"
  std::vector<std::string> values;
};

struct Refusal {
  Rejection kind;
  std::string detail;
};

// The ways a field is read, each throwing Refusal with the field named.
[[noreturn]] void refuse(Rejection kind, std::string detail) { throw Refusal{kind, std::move(detail)}; }

const std::string& field(const Fields& f, std::size_t index, const char* name) {
  if (index >= f.values.size()) {
    refuse(Rejection::kTruncated, f.type + ": no field " + std::to_string(index + 1) + " (" + name + ")");
  }
  return f.values[index];
}

const std::string& required(const Fields& f, std::size_t index, const char* name) {
  const std::string& v = field(f, index, name);
  if (v.empty()) refuse(Rejection::kTruncated, f.type + ": " + name + " is empty");
  return v;
}

// Plain decimal numbers only: strtod would also take "nan", "inf" and hex.
double number(const Fields& f, std::size_t index, const char* name) {
  const std::string& v = required(f, index, name);
  bool digit = false;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const char c = v[i];
    if (c >= '0' && c <= '9') {
      digit = true;
    } else if (!(c == '.' || ((c == '-' || c == '+') && i == 0))) {
      refuse(Rejection::kMalformedField, f.type + ": " + name + " '" + v + "' is not a number");
    }
  }
  if (!digit || v.find('.') != v.rfind('.')) {
    refuse(Rejection::kMalformedField, f.type + ": " + name + " '" + v + "' is not a number");
  }
  return std::strtod(v.c_str(), nullptr);
}

double inRange(const Fields& f, double value, double low, double high, const char* name, bool high_open = false) {
  if (!(value >= low) || (high_open ? !(value < high) : !(value <= high))) {
    std::ostringstream s;
    s << f.type << ": " << name << " " << value << " outside [" << low << ", " << high << (high_open ? ")" : "]");
    refuse(Rejection::kAbsurdValue, s.str());
  }
  return value;
}

char letter(const Fields& f, std::size_t index, const char* name, std::string_view allowed) {
  const std::string& v = required(f, index, name);
  if (v.size() != 1 || allowed.find(v[0]) == std::string_view::npos) {
    refuse(Rejection::kMalformedField, f.type + ": " + name + " '" + v + "' is not one of " + std::string(allowed));
  }
  return v[0];
}

UtcTime utcTime(const Fields& f, std::size_t index) {
  const std::string& v = required(f, index, "UTC time");
  if (v.size() < 6) refuse(Rejection::kMalformedField, f.type + ": UTC time '" + v + "' is not hhmmss[.ss]");
  const double t = number(f, index, "UTC time");
  if (v[0] == '-' || v[0] == '+') refuse(Rejection::kMalformedField, f.type + ": UTC time '" + v + "' is signed");
  const int hh = std::atoi(v.substr(0, 2).c_str());
  const int mm = std::atoi(v.substr(2, 2).c_str());
  const double ss = t - hh * 10000.0 - mm * 100.0;
  inRange(f, hh, 0, 23, "hour");
  inRange(f, mm, 0, 59, "minute");
  inRange(f, ss, 0, 61, "second", true);  // 60.x: a leap second
  return UtcTime{hh * 3600.0 + mm * 60.0 + ss};
}

// ddmm.mmmm / dddmm.mmmm and a hemisphere letter.
double angle(const Fields& f, std::size_t index, int degree_digits, const char* name, char positive, char negative) {
  const std::string& v = required(f, index, name);
  const double raw = number(f, index, name);
  const auto dot = v.find('.');
  const std::size_t int_digits = dot == std::string::npos ? v.size() : dot;
  if (v[0] == '-' || v[0] == '+' || int_digits != static_cast<std::size_t>(degree_digits + 2)) {
    refuse(Rejection::kMalformedField,
           f.type + ": " + name + " '" + v + "' is not " + (degree_digits == 2 ? "ddmm.mmmm" : "dddmm.mmmm"));
  }
  const double degrees = std::floor(raw / 100.0);
  const double minutes = raw - degrees * 100.0;
  inRange(f, minutes, 0, 60, (std::string(name) + " minutes").c_str(), true);
  double value = degrees + minutes / 60.0;
  const std::string hemisphere_name = std::string(name) + " hemisphere";
  const char hemisphere = letter(f, index + 1, hemisphere_name.c_str(), std::string{positive, negative});
  if (hemisphere == negative) value = -value;
  const double limit = degree_digits == 2 ? 90.0 : 180.0;
  return inRange(f, value, -limit, limit, name);
}

Gga readGga(const Fields& f) {
  Gga m;
  // A receiver without a fix leaves time and position empty and sends quality 0.
  m.quality = static_cast<int>(inRange(f, number(f, 5, "fix quality"), 0, 8, "fix quality"));
  if (m.quality != 0) {
    m.utc = utcTime(f, 0);
    m.lat_deg = angle(f, 1, 2, "latitude", 'N', 'S');
    m.lon_deg = angle(f, 3, 3, "longitude", 'E', 'W');
  } else {
    field(f, 4, "longitude hemisphere");
    if (!field(f, 0, "UTC time").empty()) m.utc = utcTime(f, 0);
  }
  const std::string& sats = field(f, 6, "satellites");
  if (!sats.empty()) m.satellites = static_cast<int>(inRange(f, number(f, 6, "satellites"), 0, 99, "satellites"));
  const std::string& hdop = field(f, 7, "HDOP");
  if (!hdop.empty()) m.hdop = inRange(f, number(f, 7, "HDOP"), 0, 99.99, "HDOP");
  const std::string& alt = field(f, 8, "altitude");
  if (!alt.empty()) m.altitude_m = inRange(f, number(f, 8, "altitude"), -1000, 20000, "altitude");
  letter(f, 9, "altitude unit", "M");
  return m;
}

Rmc readRmc(const Fields& f) {
  Rmc m;
  m.utc = utcTime(f, 0);
  m.valid = letter(f, 1, "status", "AV") == 'A';
  if (m.valid) {
    m.lat_deg = angle(f, 2, 2, "latitude", 'N', 'S');
    m.lon_deg = angle(f, 4, 3, "longitude", 'E', 'W');
    m.speed_knots = inRange(f, number(f, 6, "speed over ground"), 0, 200, "speed over ground (knots)");
    // A receiver at rest may leave the course empty.
    if (!field(f, 7, "course over ground").empty()) {
      m.course_deg = inRange(f, number(f, 7, "course over ground"), 0, 360, "course over ground", true);
    }
  } else {
    field(f, 7, "course over ground");
  }
  const std::string& date = required(f, 8, "date");
  if (date.size() != 6 || date.find_first_not_of("0123456789") != std::string::npos) {
    refuse(Rejection::kMalformedField, "RMC: date '" + date + "' is not ddmmyy");
  }
  m.date.day = static_cast<int>(inRange(f, std::atoi(date.substr(0, 2).c_str()), 1, 31, "day"));
  m.date.month = static_cast<int>(inRange(f, std::atoi(date.substr(2, 2).c_str()), 1, 12, "month"));
  const int yy = std::atoi(date.substr(4, 2).c_str());
  m.date.year = yy >= 80 ? 1900 + yy : 2000 + yy;
  return m;
}

double trueHeading(const Fields& f, const char* name) {
  const double h = inRange(f, number(f, 0, name), 0, 360, name, true);
  letter(f, 1, "true-heading marker", "T");
  return h;
}

SpeedOrder readSpeedOrder(const Fields& f) {
  SpeedOrder m;
  m.speed_mps = inRange(f, number(f, 0, "speed"), 0, kMaxSpeedOrder_mps, "speed (m/s)");
  m.stop = letter(f, 1, "mode", "AS") == 'S';
  const std::string& fix = field(f, 2, "fix time");
  if (!fix.empty()) m.fix_utc = utcTime(f, 2);
  m.reason = field(f, 3, "reason");
  if (m.reason.size() > 24 ||
      m.reason.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-") != std::string::npos) {
    refuse(Rejection::kMalformedField, "PUSVT: reason '" + m.reason + "' is not [a-z0-9-]{0,24}");
  }
  if (m.stop && m.speed_mps != 0.0)
    refuse(Rejection::kAbsurdValue,
           "PUSVT: a stop order with speed " + std::to_string(m.speed_mps) + " m/s (must be 0)");
  return m;
}

std::string hex2(unsigned value) {
  static const char* digits = "0123456789ABCDEF";
  return {digits[(value >> 4) & 0xF], digits[value & 0xF]};
}

std::string fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

std::string utcText(UtcTime t) {
  // Rounded to the centisecond first, so 59.999 s does not print as "60.00".
  long centis = std::lround(t.seconds_of_day * 100.0) % (86400L * 100L);
  if (centis < 0) centis += 86400L * 100L;
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%02ld%02ld%02ld.%02ld", centis / 360000, (centis / 6000) % 60,
                (centis / 100) % 60, centis % 100);
  return buffer;
}

std::string angleText(double value_deg, int degree_digits, char positive, char negative) {
  const double magnitude = std::fabs(value_deg);
  // Minutes to 5 decimals (about 2 cm), rounded before splitting so 59.999995' carries over.
  long minutes_e5 = std::lround(magnitude * 60.0 * 1e5);
  const long degrees = minutes_e5 / (60L * 100000L);
  minutes_e5 -= degrees * 60L * 100000L;
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%0*ld%02ld.%05ld,%c", degree_digits, degrees, minutes_e5 / 100000,
                minutes_e5 % 100000, value_deg < 0 ? negative : positive);
  return buffer;
}

double wrapDegrees(double deg) {
  double d = std::fmod(deg, 360.0);
  if (d < 0) d += 360.0;
  if (d >= 360.0) d = 0.0;  // fmod of -1e-17 + 360
  return d;
}

std::string headingText(double deg) {
  std::string text = fixed(wrapDegrees(deg), 1);
  return text == "360.0" ? "0.0" : text;
}

}  // namespace

std::uint8_t checksum(std::string_view body) {
  std::uint8_t sum = 0;
  for (const char c : body) sum = static_cast<std::uint8_t>(sum ^ static_cast<std::uint8_t>(c));
  return sum;
}

std::string frame(std::string_view body) { return "$" + std::string(body) + "*" + hex2(checksum(body)) + "\r\n"; }

const char* toString(Rejection r) {
  switch (r) {
    case Rejection::kNotASentence: return "not_a_sentence";
    case Rejection::kTooLong: return "too_long";
    case Rejection::kNoChecksum: return "no_checksum";
    case Rejection::kBadChecksum: return "bad_checksum";
    case Rejection::kTruncated: return "truncated";
    case Rejection::kMalformedField: return "malformed_field";
    case Rejection::kAbsurdValue: return "absurd_value";
    case Rejection::kUnknownType: return "unknown_type";
  }
  return "?";
}

ParseResult parse(std::string_view line) {
  ParseResult result;
  try {
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
    if (line.size() + 2 > kMaxSentenceLength) {
      refuse(Rejection::kTooLong, "sentence of " + std::to_string(line.size() + 2) + " characters (at most 82)");
    }
    if (line.empty() || line[0] != '$') refuse(Rejection::kNotASentence, "does not start with '$'");
    for (const char c : line) {
      if (c < 0x20 || c > 0x7E) refuse(Rejection::kNotASentence, "a character outside printable ASCII");
    }
    const auto star = line.rfind('*');
    if (star == std::string_view::npos || star + 3 != line.size()) {
      refuse(Rejection::kNoChecksum, "no *HH checksum at the end (truncated?)");
    }
    const std::string_view body = line.substr(1, star - 1);
    const std::string_view given = line.substr(star + 1);
    const std::string expected = hex2(checksum(body));
    if (given.size() != 2 || std::toupper(static_cast<unsigned char>(given[0])) != expected[0] ||
        std::toupper(static_cast<unsigned char>(given[1])) != expected[1]) {
      refuse(Rejection::kBadChecksum, "checksum " + std::string(given) + ", computed " + expected);
    }
    if (body.find_first_of("$*!") != std::string_view::npos) {
      refuse(Rejection::kNotASentence, "a reserved character ('$', '*' or '!') inside the sentence");
    }
    Fields f;
    const auto comma = body.find(',');
    const std::string address(body.substr(0, comma));
    if (!address.empty() && address[0] == 'P') {
      f.type = address;
    } else if (address.size() == 5) {
      f.talker = address.substr(0, 2);
      f.type = address.substr(2);
    } else {
      refuse(Rejection::kNotASentence, "address field '" + address + "' is not TTSSS");
    }
    if (comma != std::string_view::npos) {
      std::string_view rest = body.substr(comma + 1);
      while (true) {
        const auto next = rest.find(',');
        f.values.emplace_back(rest.substr(0, next));
        if (next == std::string_view::npos) break;
        rest.remove_prefix(next + 1);
      }
    }
    if (f.type == "GGA") {
      result.message = readGga(f);
    } else if (f.type == "RMC") {
      result.message = readRmc(f);
    } else if (f.type == "HDT") {
      result.message = Hdt{trueHeading(f, "heading")};
    } else if (f.type == "HSC") {
      result.message = Hsc{trueHeading(f, "heading to steer")};
    } else if (f.type == "PUSVT") {
      result.message = readSpeedOrder(f);
    } else {
      refuse(Rejection::kUnknownType, "sentence type " + f.type + " is not read here");
    }
  } catch (const Refusal& r) {
    result.message.reset();
    result.rejection = r.kind;
    result.detail = r.detail;
  }
  return result;
}

std::string toSentence(const Gga& m, std::string_view talker) {
  std::string body = std::string(talker) + "GGA,";
  if (m.quality == 0) {
    body += utcText(m.utc) + ",,,,,0,00,99.99,,M,,M,,";
  } else {
    body += utcText(m.utc) + "," + angleText(m.lat_deg, 2, 'N', 'S') + "," + angleText(m.lon_deg, 3, 'E', 'W') + "," +
            std::to_string(m.quality) + "," + (m.satellites < 10 ? "0" : "") + std::to_string(m.satellites) + "," +
            fixed(m.hdop, 2) + "," + fixed(m.altitude_m, 1) + ",M,0.0,M,,";
  }
  return frame(body);
}

std::string toSentence(const Rmc& m, std::string_view talker) {
  char date[8];
  std::snprintf(date, sizeof date, "%02d%02d%02d", m.date.day, m.date.month, m.date.year % 100);
  std::string body = std::string(talker) + "RMC," + utcText(m.utc) + ",";
  if (m.valid) {
    body += "A," + angleText(m.lat_deg, 2, 'N', 'S') + "," + angleText(m.lon_deg, 3, 'E', 'W') + "," +
            fixed(m.speed_knots, 2) + "," + headingText(m.course_deg) + "," + date + ",,,A";
  } else {
    body += "V,,,,,,," + std::string(date) + ",,,N";
  }
  return frame(body);
}

std::string toSentence(const Hdt& m, std::string_view talker) {
  return frame(std::string(talker) + "HDT," + headingText(m.heading_deg) + ",T");
}

std::string toSentence(const Hsc& m, std::string_view talker) {
  return frame(std::string(talker) + "HSC," + headingText(m.heading_deg) + ",T,,M");
}

std::string toSentence(const SpeedOrder& m) {
  return frame("PUSVT," + fixed(m.stop ? 0.0 : m.speed_mps, 2) + "," + (m.stop ? "S" : "A") + "," +
               (m.fix_utc ? utcText(*m.fix_utc) : "") + "," + m.reason);
}

std::uint64_t Counters::totalRejected() const {
  std::uint64_t total = 0;
  for (const auto n : rejected) total += n;
  return total;
}

std::string Counters::summary() const {
  std::string s = "accepted=" + std::to_string(accepted);
  for (std::size_t i = 0; i < kRejectionKinds; ++i) {
    s += " " + std::string(toString(static_cast<Rejection>(i))) + "=" + std::to_string(rejected[i]);
  }
  return s;
}

void StreamReader::line(std::string_view text, std::vector<Message>& out) {
  while (!text.empty() && text.back() == '\r') text.remove_suffix(1);
  if (text.empty()) return;
  ParseResult r = parse(text);
  if (r.message) {
    ++counters_.accepted;
    out.push_back(std::move(*r.message));
  } else {
    ++counters_.rejected[static_cast<std::size_t>(*r.rejection)];
    last_rejection_ = r.detail;
  }
}

std::vector<Message> StreamReader::feed(std::string_view bytes) {
  std::vector<Message> out;
  for (const char c : bytes) {
    if (c == '\n') {
      if (overflowed_) {
        overflowed_ = false;
      } else {
        line(pending_, out);
      }
      pending_.clear();
      continue;
    }
    if (overflowed_) continue;
    if (c == '$' && !pending_.empty()) {
      // A new sentence starts before the old one ended: the old one was cut short.
      line(pending_, out);
      pending_.clear();
    }
    pending_.push_back(c);
    if (pending_.size() > kMaxSentenceLength) {
      ++counters_.rejected[static_cast<std::size_t>(Rejection::kTooLong)];
      last_rejection_ = "a line longer than 82 characters";
      overflowed_ = true;
      pending_.clear();
    }
  }
  return out;
}

std::vector<Message> StreamReader::feedDatagram(std::string_view datagram) {
  std::vector<Message> out = feed(datagram);
  if (!pending_.empty() && !overflowed_) line(pending_, out);
  pending_.clear();
  overflowed_ = false;
  return out;
}

double headingDegFromYaw(double yaw_rad) { return wrapDegrees(90.0 - yaw_rad * 180.0 / kPi); }

double yawFromHeadingDeg(double heading_deg) {
  double yaw = (90.0 - heading_deg) * kPi / 180.0;
  yaw = std::remainder(yaw, 2.0 * kPi);  // (-pi, pi]
  return yaw;
}

}  // namespace usv::nmea
