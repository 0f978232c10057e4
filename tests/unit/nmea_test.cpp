#include <gtest/gtest.h>

#include <cmath>

#include "usv/nmea/line.hpp"
#include "usv/nmea/nmea.hpp"

using namespace usv;
using nmea::Rejection;

namespace {

template <typename T>
T parsed(const std::string& line) {
  const nmea::ParseResult r = nmea::parse(line);
  EXPECT_TRUE(r.message.has_value()) << line << ": " << r.detail;
  EXPECT_TRUE(r.message && std::holds_alternative<T>(*r.message)) << line;
  return r.message && std::holds_alternative<T>(*r.message) ? std::get<T>(*r.message) : T{};
}

Rejection rejected(const std::string& line) {
  const nmea::ParseResult r = nmea::parse(line);
  EXPECT_FALSE(r.message.has_value()) << line;
  EXPECT_TRUE(r.rejection.has_value()) << line;
  return r.rejection.value_or(Rejection::kUnknownType);
}

}  // namespace

TEST(Nmea, ChecksumOfAPublishedSentence) {
  // The GGA example of the NMEA 0183 literature, checksum *47.
  EXPECT_EQ(nmea::checksum("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), 0x47);
  const nmea::Gga g = parsed<nmea::Gga>("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47\r\n");
  EXPECT_NEAR(g.lat_deg, 48.0 + 7.038 / 60.0, 1e-12);
  EXPECT_NEAR(g.lon_deg, 11.0 + 31.0 / 60.0, 1e-12);
  EXPECT_EQ(g.quality, 1);
  EXPECT_EQ(g.satellites, 8);
  EXPECT_NEAR(g.hdop, 0.9, 1e-12);
  EXPECT_NEAR(g.utc.seconds_of_day, 12 * 3600 + 35 * 60 + 19, 1e-9);
}

TEST(Nmea, GgaRoundTripInEveryHemisphere) {
  for (const double lat : {43.2951234567, -33.8712345, 0.0000004}) {
    for (const double lon : {5.3712345678, -70.6012345, 179.99999}) {
      nmea::Gga g;
      g.utc = {3600.0 * 23 + 59 * 60 + 59.994};
      g.lat_deg = lat;
      g.lon_deg = lon;
      g.quality = 4;
      g.satellites = 12;
      g.hdop = 0.7;
      const std::string s = nmea::toSentence(g);
      EXPECT_LE(s.size(), nmea::kMaxSentenceLength);
      const nmea::Gga back = parsed<nmea::Gga>(s);
      // 1e-5 minute = 1.7e-7 degree (2 cm).
      EXPECT_NEAR(back.lat_deg, lat, 1e-7) << s;
      EXPECT_NEAR(back.lon_deg, lon, 1e-7) << s;
      EXPECT_EQ(back.quality, 4);
      EXPECT_NEAR(back.utc.seconds_of_day, g.utc.seconds_of_day, 0.006);
    }
  }
}

TEST(Nmea, NoFixGgaAndVoidRmcParseAsNoFix) {
  nmea::Gga g;
  g.quality = 0;
  g.utc = {100.0};
  EXPECT_EQ(parsed<nmea::Gga>(nmea::toSentence(g)).quality, 0);
  nmea::Rmc r;
  r.valid = false;
  r.utc = {100.0};
  r.date = {15, 12, 2026};
  const nmea::Rmc back = parsed<nmea::Rmc>(nmea::toSentence(r));
  EXPECT_FALSE(back.valid);
  EXPECT_EQ(back.date.year, 2026);
}

TEST(Nmea, RmcRoundTrip) {
  nmea::Rmc r;
  r.utc = {45296.25};
  r.valid = true;
  r.lat_deg = 43.3;
  r.lon_deg = 5.35;
  r.speed_knots = 9.72;
  r.course_deg = 359.96;  // rounds to 0.0, never "360.0"
  r.date = {15, 12, 2026};
  const std::string s = nmea::toSentence(r);
  const nmea::Rmc back = parsed<nmea::Rmc>(s);
  EXPECT_TRUE(back.valid);
  EXPECT_NEAR(back.speed_knots, 9.72, 1e-9);
  EXPECT_NEAR(back.course_deg, 0.0, 1e-9) << s;
  EXPECT_EQ(back.date.day, 15);
  EXPECT_EQ(back.date.month, 12);
}

TEST(Nmea, HeadingSentencesAndOrders) {
  EXPECT_NEAR(parsed<nmea::Hdt>(nmea::toSentence(nmea::Hdt{274.3})).heading_deg, 274.3, 1e-9);
  EXPECT_NEAR(parsed<nmea::Hsc>(nmea::toSentence(nmea::Hsc{12.5})).heading_deg, 12.5, 1e-9);
  nmea::SpeedOrder order;
  order.speed_mps = 7.25;
  order.fix_utc = nmea::UtcTime{3723.45};
  const nmea::SpeedOrder back = parsed<nmea::SpeedOrder>(nmea::toSentence(order));
  EXPECT_FALSE(back.stop);
  EXPECT_NEAR(back.speed_mps, 7.25, 1e-9);
  ASSERT_TRUE(back.fix_utc.has_value());
  EXPECT_NEAR(back.fix_utc->seconds_of_day, 3723.45, 1e-6);
  nmea::SpeedOrder stop;
  stop.stop = true;
  stop.reason = "fix-lost";
  const nmea::SpeedOrder stop_back = parsed<nmea::SpeedOrder>(nmea::toSentence(stop));
  EXPECT_TRUE(stop_back.stop);
  EXPECT_EQ(stop_back.reason, "fix-lost");
  EXPECT_EQ(stop_back.speed_mps, 0.0);
}

TEST(Nmea, AnglesBetweenNauticalAndProjectFrames) {
  EXPECT_NEAR(nmea::headingDegFromYaw(0.0), 90.0, 1e-12);         // east
  EXPECT_NEAR(nmea::headingDegFromYaw(M_PI / 2), 0.0, 1e-12);     // north
  EXPECT_NEAR(nmea::headingDegFromYaw(-M_PI / 2), 180.0, 1e-12);  // south
  EXPECT_NEAR(nmea::headingDegFromYaw(M_PI), 270.0, 1e-12);       // west
  for (const double yaw : {-3.0, -1.0, 0.0, 0.5, 3.1}) {
    EXPECT_NEAR(nmea::yawFromHeadingDeg(nmea::headingDegFromYaw(yaw)), yaw, 1e-12);
  }
}

TEST(Nmea, RefusesChecksumErrorsTruncationAndAbsurdValues) {
  const std::string good = "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47";
  EXPECT_EQ(rejected("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*48"), Rejection::kBadChecksum);
  EXPECT_EQ(rejected("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*4"), Rejection::kNoChecksum);
  EXPECT_EQ(rejected(good.substr(0, 30)), Rejection::kNoChecksum);
  EXPECT_EQ(rejected(nmea::frame("GPGGA,123519,4807.038,N,01131.000")), Rejection::kTruncated);
  EXPECT_EQ(rejected(nmea::frame("GPGGA,123519,,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,")), Rejection::kTruncated);
  EXPECT_EQ(rejected(nmea::frame("GPGGA,123519,9107.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,")),
            Rejection::kAbsurdValue);  // latitude 91
  EXPECT_EQ(rejected(nmea::frame("GPGGA,123519,4867.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,")),
            Rejection::kAbsurdValue);  // 67 minutes
  EXPECT_EQ(rejected(nmea::frame("GPGGA,253519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,")),
            Rejection::kAbsurdValue);  // hour 25
  EXPECT_EQ(rejected(nmea::frame("GPGGA,123519,4807.038,N,01131.000,E,9,08,0.9,545.4,M,46.9,M,,")),
            Rejection::kAbsurdValue);  // quality 9
  EXPECT_EQ(rejected(nmea::frame("GPGGA,123519,4807.038,X,01131.000,E,1,08,0.9,545.4,M,46.9,M,,")),
            Rejection::kMalformedField);
  EXPECT_EQ(rejected(nmea::frame("GPGGA,123519,nan,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,")),
            Rejection::kMalformedField);
  EXPECT_EQ(rejected(nmea::frame("HEHDT,360.0,T")), Rejection::kAbsurdValue);
  EXPECT_EQ(rejected(nmea::frame("HEHDT,-1.0,T")), Rejection::kAbsurdValue);
  EXPECT_EQ(rejected(nmea::frame("HEHDT,inf,T")), Rejection::kMalformedField);
  EXPECT_EQ(rejected(nmea::frame("IIHSC,90.0")), Rejection::kTruncated);
  EXPECT_EQ(rejected(nmea::frame("PUSVT,99.0,A,,")), Rejection::kAbsurdValue);
  EXPECT_EQ(rejected(nmea::frame("PUSVT,3.0,S,,fix-lost")), Rejection::kAbsurdValue);
  EXPECT_EQ(rejected(nmea::frame("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,231394,003.1,W")),
            Rejection::kAbsurdValue);  // 23rd month... of day 23, month 13
  EXPECT_EQ(rejected(nmea::frame("GPXYZ,1,2")), Rejection::kUnknownType);
  EXPECT_EQ(rejected("GPGGA,123519*00"), Rejection::kNotASentence);
  EXPECT_EQ(rejected("$" + std::string(90, 'A') + "*00"), Rejection::kTooLong);
}

TEST(Nmea, StreamReaderSplitsLinesAndCountsRefusals) {
  nmea::StreamReader reader;
  const std::string gga = "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47\r\n";
  const std::string hdt = nmea::toSentence(nmea::Hdt{10.0});
  std::string stream = "noise" + gga.substr(0, 20) + gga;  // noise, a cut-off sentence, a whole one
  stream += "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*11\r\n";  // bad checksum
  stream += std::string(200, 'x') + "\r\n";                                           // far too long
  stream += hdt;
  std::vector<nmea::Message> got;
  // Fed in small pieces, as a serial line delivers them.
  for (std::size_t i = 0; i < stream.size(); i += 7) {
    for (auto& m : reader.feed(std::string_view(stream).substr(i, 7))) got.push_back(std::move(m));
  }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_TRUE(std::holds_alternative<nmea::Gga>(got[0]));
  EXPECT_TRUE(std::holds_alternative<nmea::Hdt>(got[1]));
  const nmea::Counters& c = reader.counters();
  EXPECT_EQ(c.accepted, 2u);
  EXPECT_EQ(c.rejectedOf(Rejection::kNotASentence), 1u);  // "noise"
  EXPECT_EQ(c.rejectedOf(Rejection::kNoChecksum), 1u);    // the sentence cut short by the next '$'
  EXPECT_EQ(c.rejectedOf(Rejection::kBadChecksum), 1u);
  EXPECT_EQ(c.rejectedOf(Rejection::kTooLong), 1u);
  EXPECT_EQ(c.totalRejected(), 4u);
  EXPECT_NE(c.summary().find("bad_checksum=1"), std::string::npos);
}

TEST(Nmea, DatagramWithoutFinalLineFeedIsParsed) {
  nmea::StreamReader reader;
  std::string datagram = nmea::toSentence(nmea::Hsc{45.0});
  datagram += nmea::toSentence(nmea::SpeedOrder{5.0, false, "", std::nullopt});
  datagram.resize(datagram.size() - 2);  // no CR LF after the last sentence
  EXPECT_EQ(reader.feedDatagram(datagram).size(), 2u);
  EXPECT_EQ(reader.feedDatagram("$IIHSC,45.0,T,,M*").size(), 0u);  // truncated checksum
  EXPECT_EQ(reader.counters().rejectedOf(Rejection::kNoChecksum), 1u);
}

TEST(NmeaLine, LineSpecsAndTheirErrors) {
  const nmea::LineSpec udp = nmea::parseLineSpec("udp:29480", "--orders");
  EXPECT_EQ(udp.kind, nmea::LineSpec::Kind::kUdp);
  EXPECT_EQ(udp.port, 29480);
  EXPECT_EQ(nmea::parseLineSpec("pty:/tmp/boat.orders", "--orders").kind, nmea::LineSpec::Kind::kPty);
  EXPECT_EQ(nmea::parseLineSpec("/dev/ttyUSB1", "--autopilot").path, "/dev/ttyUSB1");
  for (const char* bad : {"udp:0", "udp:70000", "udp:12x", "udp:", "pty:", "ttyUSB1", ""}) {
    try {
      nmea::parseLineSpec(bad, "--autopilot");
      ADD_FAILURE() << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--autopilot"), std::string::npos) << e.what();
    }
  }
}
