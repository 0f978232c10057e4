// Test helper: a reader that goes silent without leaving, as a process does that ends
// without DDS teardown: reads one usv/run_status sample, withdraws its readers when asked
// (Participant::withdrawReaders), then stops itself with SIGSTOP, so that it can neither
// acknowledge nor announce anything more. Its participant lease is 30 s: its peers keep it.
//   silent_reader PROFILE.xml [--withdraw]
#include <csignal>
#include <chrono>
#include <iostream>
#include <string>

#include "usv/dds/subscriber.hpp"
#include "usv/dds/topics.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: silent_reader PROFILE.xml [--withdraw]\n";
    return 2;
  }
  try {
    usv::dds::DdsOptions options;
    options.profile_file = argv[1];
    options.profile_source = "test";
    options.participant_lease_s = 30.0;
    options.lease_announcement_s = 10.0;
    usv::dds::Participant participant(options, "silent_reader");
    usv::dds::Subscriber<usv::dds::RunStatusTopic> statuses(participant, 1);
    if (!statuses.waitForData(std::chrono::seconds(30))) {
      std::cerr << "silent_reader: no sample within 30 s\n";
      return 1;
    }
    if (argc > 2 && std::string(argv[2]) == "--withdraw") participant.withdrawReaders();
    std::raise(SIGSTOP);
    usv::dds::endProcessWithoutTeardown(0);
  } catch (const std::exception& error) {
    std::cerr << "silent_reader: " << error.what() << "\n";
    return 1;
  }
}
