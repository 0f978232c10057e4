// Test helper: publishes the sample of sample_fill.hpp on one topic (for keyed topics one
// per vessel id 1..N), waits until a reader has acknowledged it, then exits.
//   sample_writer [DDS options] TOPIC [N] [--hold]
// --hold: keep writing every 100 ms until killed (a live agent), instead of exiting.
#include <chrono>
#include <iostream>
#include <string>
#include <thread>

#include "usv/dds/publisher.hpp"
#include "usv/dds/topics.hpp"
#include "sample_fill.hpp"

using namespace std::chrono_literals;

namespace usv {
namespace {

template <class Topic>
int publish(dds::Participant& participant, int instances, bool hold) {
  dds::Publisher<Topic> publisher(participant, static_cast<std::size_t>(instances));
  if (!publisher.waitForMatched(1, 30s)) {
    std::cerr << "sample_writer: no reader matched " << Topic::kName << "\n";
    return 1;
  }
  typename Topic::Type sample;
  test::fill(sample);
  do {
    for (int i = 1; i <= (Topic::kKeyed ? instances : 1); ++i) {
      if constexpr (Topic::kKeyed) sample.vessel_id(static_cast<std::uint16_t>(i));
      if (!publisher.write(sample)) return 1;
    }
    if (hold) std::this_thread::sleep_for(100ms);
  } while (hold);
  if (!publisher.waitForAcknowledgments(30s)) return 1;
  std::this_thread::sleep_for(200ms);
  return 0;
}

}  // namespace
}  // namespace usv

int main(int argc, char** argv) {
  try {
    const usv::dds::DdsOptions options = usv::dds::takeDdsFlags(argc, argv);
    if (argc < 2) {
      std::cerr << "usage: sample_writer [DDS options] TOPIC [N] [--hold]\n";
      return 2;
    }
    const std::string topic = argv[1];
    const int instances = argc > 2 ? std::stoi(argv[2]) : 1;
    const bool hold = argc > 3 && std::string(argv[3]) == "--hold";
    usv::dds::Participant participant(options, "sample_writer");
    int status = 2;
    usv::dds::forEachTopic([&](auto traits) {
      using Topic = decltype(traits);
      if (topic == Topic::kName) status = usv::publish<Topic>(participant, instances, hold);
    });
    return status;
  } catch (const std::exception& error) {
    std::cerr << "sample_writer: " << error.what() << "\n";
    return 2;
  }
}
