// usv::geo::LocalFrame against GeographicLib's own command-line tool CartConvert (Debian
// geographiclib-tools): the same LocalCartesian frame, computed by another program, must
// give the same metres and degrees.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "usv/geo/local_frame.hpp"

using namespace usv;

namespace {

constexpr const char* kCartConvert = "/usr/bin/CartConvert";

/// Runs CartConvert on `input` lines and returns its output lines (three numbers each).
std::vector<std::array<double, 3>> cartConvert(const std::string& arguments, const std::string& input) {
  // One file per test: ctest -j runs this binary's tests as parallel processes.
  const std::string input_file = ::testing::TempDir() + "cartconvert_input_" +
                                 ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".txt";
  std::ofstream(input_file) << input;
  const std::string command = std::string(kCartConvert) + " " + arguments + " --input-file " + input_file;
  FILE* pipe = popen(command.c_str(), "r");
  EXPECT_NE(pipe, nullptr) << command;
  std::vector<std::array<double, 3>> rows;
  if (pipe == nullptr) return rows;
  std::array<double, 3> row{};
  while (std::fscanf(pipe, "%lf %lf %lf", &row[0], &row[1], &row[2]) == 3) rows.push_back(row);
  EXPECT_EQ(pclose(pipe), 0) << command << " failed (is geographiclib-tools installed? deploy/setup.sh)";
  std::remove(input_file.c_str());
  return rows;
}

struct Case {
  geo::GeoPoint origin;
  std::vector<geo::GeoPoint> points;
};

std::string originArguments(geo::GeoPoint origin) {
  std::ostringstream out;
  out.precision(12);
  out << "-l " << origin.lat_deg << " " << origin.lon_deg << " 0 -p 9";
  return out.str();
}

// A few places and points: the example archipelago, the equator across the antimeridian,
// the far south, points up to ~20 km away.
const std::vector<Case> kCases = {
    {{59.33, 18.90}, {{59.331526, 18.898946}, {59.3, 18.95}, {59.5, 18.6}, {59.33, 18.90}}},
    {{0.0, 179.99}, {{0.05, -179.98}, {-0.1, 179.9}}},
    {{-54.8, -68.3}, {{-54.9, -68.1}, {-54.75, -68.45}}},
};

}  // namespace

TEST(LocalFrame, ForwardAgreesWithCartConvert) {
  for (const Case& c : kCases) {
    const geo::LocalFrame frame(c.origin);
    std::ostringstream input;
    input.precision(12);
    for (const geo::GeoPoint& p : c.points) input << p.lat_deg << " " << p.lon_deg << " 0\n";
    const auto rows = cartConvert(originArguments(c.origin), input.str());
    ASSERT_EQ(rows.size(), c.points.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const geom::Vec2 local = frame.toLocal(c.points[i]);
      EXPECT_NEAR(local.x, rows[i][0], 1e-6) << "point " << i << " of origin " << c.origin.lat_deg;
      EXPECT_NEAR(local.y, rows[i][1], 1e-6) << "point " << i << " of origin " << c.origin.lat_deg;
    }
  }
}

TEST(LocalFrame, ReverseIsTheInverseOfCartConvertsForward) {
  // Metres -> degrees by us, degrees -> metres by CartConvert: the same metres again.
  const std::vector<geom::Vec2> locals = {{0, 0}, {-450, 320}, {2500, -1800}, {-20000, 15000}};
  for (const Case& c : kCases) {
    const geo::LocalFrame frame(c.origin);
    std::ostringstream input;
    input.precision(15);
    for (const geom::Vec2& p : locals) {
      const geo::GeoPoint g = frame.toGeodetic(p);
      input << g.lat_deg << " " << g.lon_deg << " 0\n";
    }
    const auto rows = cartConvert(originArguments(c.origin), input.str());
    ASSERT_EQ(rows.size(), locals.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      EXPECT_NEAR(rows[i][0], locals[i].x, 1e-5) << "point " << i << " of origin " << c.origin.lat_deg;
      EXPECT_NEAR(rows[i][1], locals[i].y, 1e-5) << "point " << i << " of origin " << c.origin.lat_deg;
    }
  }
}

TEST(LocalFrame, DegreesToMetresAndBackRoundTrip) {
  for (const Case& c : kCases) {
    const geo::LocalFrame frame(c.origin);
    for (const geo::GeoPoint& p : c.points) {
      const geo::GeoPoint back = frame.toGeodetic(frame.toLocal(p));
      EXPECT_NEAR(back.lat_deg, p.lat_deg, 1e-10);
      double dlon = back.lon_deg - p.lon_deg;
      if (dlon > 180) dlon -= 360;
      if (dlon < -180) dlon += 360;
      EXPECT_NEAR(dlon, 0.0, 1e-10);
    }
  }
}

TEST(LocalFrame, RefusesOriginsThatAreNoPlace) {
  EXPECT_THROW(geo::LocalFrame({91.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(geo::LocalFrame({0.0, 181.0}), std::invalid_argument);
  EXPECT_THROW(geo::LocalFrame({90.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(geo::LocalFrame({std::nan(""), 0.0}), std::invalid_argument);
  EXPECT_EQ(geo::geoPointProblem({59.0, 18.0}), "");
  EXPECT_NE(geo::geoPointProblem({18.0, 359.0}).find("longitude"), std::string::npos);
}
