// DDS command-line flags and environment fallbacks (no participant is created).
#include <gtest/gtest.h>

#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "usv/dds/options.hpp"

using usv::dds::DdsOptions;
using usv::dds::takeDdsFlags;

namespace {

class DdsFlags : public ::testing::Test {
 protected:
  void SetUp() override {
    unsetenv("USV_DDS_PROFILE");
    unsetenv("USV_DDS_DOMAIN");
  }
  void TearDown() override { SetUp(); }
};

}  // namespace

TEST_F(DdsFlags, DefaultsAreTheLocalhostProfileAndDomainZero) {
  std::vector<std::string> args{"prog"};
  const DdsOptions options = takeDdsFlags(args);
  EXPECT_EQ(options.profile_file, usv::dds::defaultProfileFile());
  EXPECT_NE(options.profile_file.find("deploy/profiles/localhost.xml"), std::string::npos);
  EXPECT_EQ(options.profile_source, "default");
  EXPECT_EQ(options.domain_id, 0);
  EXPECT_EQ(options.participant_profile, "usv.participant");
}

TEST_F(DdsFlags, FlagsAreRemovedAndTheRestKeepsItsOrder) {
  std::vector<std::string> args{"prog", "--vessel", "3", "--dds-profile", "a.xml", "--domain=7", "scenario.yaml"};
  const DdsOptions options = takeDdsFlags(args);
  EXPECT_EQ(options.profile_file, "a.xml");
  EXPECT_EQ(options.profile_source, "--dds-profile");
  EXPECT_EQ(options.domain_id, 7);
  EXPECT_EQ(args, (std::vector<std::string>{"prog", "--vessel", "3", "scenario.yaml"}));
}

TEST_F(DdsFlags, ArgvIsCompactedInPlace) {
  std::string storage[] = {"prog", "--domain", "12", "x", "--dds-profile=b.xml", "y"};
  char* argv[] = {storage[0].data(),
                  storage[1].data(),
                  storage[2].data(),
                  storage[3].data(),
                  storage[4].data(),
                  storage[5].data(),
                  nullptr};
  int argc = 6;
  const DdsOptions options = takeDdsFlags(argc, argv);
  EXPECT_EQ(options.domain_id, 12);
  EXPECT_EQ(options.profile_file, "b.xml");
  ASSERT_EQ(argc, 3);
  EXPECT_STREQ(argv[0], "prog");
  EXPECT_STREQ(argv[1], "x");
  EXPECT_STREQ(argv[2], "y");
  EXPECT_EQ(argv[3], nullptr);
}

TEST_F(DdsFlags, EnvironmentIsUsedWhenFlagsAreAbsentAndFlagsWin) {
  setenv("USV_DDS_PROFILE", "/etc/usv/env.xml", 1);
  setenv("USV_DDS_DOMAIN", "42", 1);
  std::vector<std::string> args{"prog"};
  DdsOptions options = takeDdsFlags(args);
  EXPECT_EQ(options.profile_file, "/etc/usv/env.xml");
  EXPECT_EQ(options.profile_source, "USV_DDS_PROFILE");
  EXPECT_EQ(options.domain_id, 42);

  args = {"prog", "--domain", "3", "--dds-profile", "flag.xml"};
  options = takeDdsFlags(args);
  EXPECT_EQ(options.domain_id, 3);
  EXPECT_EQ(options.profile_file, "flag.xml");
}

TEST_F(DdsFlags, BadValuesAreErrorsNamingTheFlag) {
  auto errorOf = [](std::vector<std::string> args) -> std::string {
    try {
      takeDdsFlags(args);
    } catch (const std::invalid_argument& error) {
      return error.what();
    }
    return "";
  };
  EXPECT_NE(errorOf({"prog", "--domain"}).find("--domain"), std::string::npos);
  EXPECT_NE(errorOf({"prog", "--domain", "x7"}).find("--domain"), std::string::npos);
  EXPECT_NE(errorOf({"prog", "--domain", "233"}).find("0..232"), std::string::npos);
  EXPECT_NE(errorOf({"prog", "--domain=-1"}).find("--domain"), std::string::npos);
  EXPECT_NE(errorOf({"prog", "--dds-profile"}).find("--dds-profile"), std::string::npos);
  EXPECT_NE(errorOf({"prog", "--dds-profile="}).find("--dds-profile"), std::string::npos);

  setenv("USV_DDS_DOMAIN", "many", 1);
  EXPECT_NE(errorOf({"prog"}).find("USV_DDS_DOMAIN"), std::string::npos);
}

TEST_F(DdsFlags, HelpTextNamesFlagsAndEnvironment) {
  const std::string help = usv::dds::ddsFlagsHelp();
  for (const char* word : {"--dds-profile", "--domain", "USV_DDS_PROFILE", "USV_DDS_DOMAIN", "localhost.xml"}) {
    EXPECT_NE(help.find(word), std::string::npos) << word;
  }
}

// DDS-Security flags (docs/security.md).
TEST_F(DdsFlags, SecureSelectsTheSecureProfileAndPkiFlagsAreTaken) {
  unsetenv("USV_PKI_DIR");
  unsetenv("USV_PKI_IDENTITY");
  std::vector<std::string> args{"prog", "--secure", "--pki", "/tmp/p", "--pki-identity=agent-2", "x"};
  const DdsOptions options = takeDdsFlags(args);
  EXPECT_EQ(options.profile_file, usv::dds::secureProfileFile());
  EXPECT_NE(options.profile_file.find("deploy/profiles/secure.xml"), std::string::npos);
  EXPECT_EQ(options.profile_source, "--secure");
  EXPECT_EQ(options.pki_dir, "/tmp/p");
  EXPECT_EQ(options.pki_identity, "agent-2");
  EXPECT_EQ(args, (std::vector<std::string>{"prog", "x"}));
  // A role default does not override an identity given.
  EXPECT_EQ(usv::dds::withDefaultIdentity(options, "world").pki_identity, "agent-2");
}

TEST_F(DdsFlags, PkiFromTheEnvironmentAndTheRoleDefault) {
  setenv("USV_PKI_DIR", "/tmp/q", 1);
  unsetenv("USV_PKI_IDENTITY");
  std::vector<std::string> args{"prog"};
  const DdsOptions options = usv::dds::withDefaultIdentity(takeDdsFlags(args), "world");
  EXPECT_EQ(options.pki_dir, "/tmp/q");
  EXPECT_EQ(options.pki_identity, "world");
  EXPECT_EQ(usv::dds::vesselCommandPartition(7), "vessel_7");
  unsetenv("USV_PKI_DIR");
  std::vector<std::string> empty{"prog", "--pki-identity", ""};
  EXPECT_THROW(takeDdsFlags(empty), std::invalid_argument);
}
