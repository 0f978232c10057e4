#pragma once
// What the in-process DDS tests share: samples through the transports, and the localhost
// profile of deploy/profiles/.

#include <gtest/gtest.h>

#include <string>

#include <fastrtps/attributes/LibrarySettingsAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "usv/dds/options.hpp"

namespace usv::test {

// Writer and reader share the test's process; without this Fast DDS would hand samples over
// in memory and the transports, fragmentation and resource limits would go untested.
class NoIntraprocessDelivery : public ::testing::Environment {
 public:
  void SetUp() override {
    eprosima::fastrtps::LibrarySettingsAttributes settings;
    settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
  }
};
inline const auto* const kNoIntraprocessDelivery = ::testing::AddGlobalTestEnvironment(new NoIntraprocessDelivery);

inline std::string sourcePath(const std::string& relative) { return std::string(USV_SOURCE_DIR) + "/" + relative; }

/// deploy/profiles/localhost.xml, the default profile a user gets.
inline dds::DdsOptions localhostOptions() {
  dds::DdsOptions options;
  options.profile_file = sourcePath("deploy/profiles/localhost.xml");
  options.profile_source = "test";
  return options;
}

}  // namespace usv::test
