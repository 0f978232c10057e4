// Runs with any participant profile, given as a user gives it: --dds-profile FILE and
// --domain N (see the ctest registrations in CMakeLists.txt). Two participants of this
// process exchange samples over the transports of that profile.
//   --expect-loopback-only   also check that every UDP socket of this network namespace
//                            is bound to 127.0.0.1 (localhost and discovery-server
//                            profiles; the discovery server itself runs in the namespace).
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>

#include <fastrtps/attributes/LibrarySettingsAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "usv/dds/publisher.hpp"
#include "usv/dds/subscriber.hpp"

using namespace std::chrono_literals;

namespace usv {
namespace {

dds::DdsOptions g_options;
bool g_expect_loopback_only = false;

msg::VesselState state(std::uint16_t id, std::uint64_t tick) {
  msg::VesselState s;
  s.vessel_id(id);
  s.tick(tick);
  s.x_m(1.5 * id);
  return s;
}

TEST(Profile, TwoParticipantsExchangeKeyedSamples) {
  std::cout << dds::describe(g_options) << "\n";
  dds::Participant world(g_options, "world");
  dds::Participant agent(g_options, "agent");
  dds::Publisher<dds::VesselStateTopic> publisher(world, 20);
  dds::Subscriber<dds::VesselStateTopic> subscriber(agent, 20);
  ASSERT_TRUE(publisher.waitForMatched(1, 30s)) << "no match: discovery failed with this profile";
  for (std::uint16_t id = 1; id <= 20; ++id) ASSERT_TRUE(publisher.write(state(id, 1)));
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (subscriber.latestByKey().size() < 20 && std::chrono::steady_clock::now() < deadline) {
    subscriber.waitForData(200ms);
    subscriber.takeAll();
  }
  EXPECT_EQ(subscriber.latestByKey().size(), 20u);
}

TEST(Profile, SocketsAreLoopbackOnlyWhenExpected) {
  if (!g_expect_loopback_only) GTEST_SKIP() << "profile not expected to stay on loopback";
  dds::Participant participant(g_options, "socket-check");
  dds::Subscriber<dds::VesselCommandTopic> subscriber(participant, 4);
  std::this_thread::sleep_for(500ms);
  std::ifstream table("/proc/net/udp");
  std::string line;
  std::getline(table, line);
  int sockets = 0;
  while (std::getline(table, line)) {
    std::istringstream fields(line);
    std::string slot, local;
    fields >> slot >> local;
    ++sockets;
    EXPECT_EQ(local.substr(0, 8), "0100007F") << "socket " << local << " is not on 127.0.0.1";
  }
  EXPECT_GT(sockets, 0);
}

}  // namespace
}  // namespace usv

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  try {
    usv::g_options = usv::dds::takeDdsFlags(argc, argv);
  } catch (const std::exception& error) {
    std::cerr << error.what() << "\n" << usv::dds::ddsFlagsHelp();
    return 2;
  }
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--expect-loopback-only") == 0) {
      usv::g_expect_loopback_only = true;
    } else {
      std::cerr << "unknown argument " << argv[i] << "\n";
      return 2;
    }
  }
  // Both participants live in this process: make the samples cross the transports.
  eprosima::fastrtps::LibrarySettingsAttributes settings;
  settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
  return RUN_ALL_TESTS();
}
