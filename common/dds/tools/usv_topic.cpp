// usv_topic: look at the USV topics from the command line (handy for bridge writers).
//   usv_topic [DDS options] list
//   usv_topic [DDS options] echo TOPIC [--count N] [--timeout S] [--fleet N]
// Reads only; writes nothing.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "usv/cli/command_line.hpp"
#include "usv/dds/json.hpp"
#include "usv/dds/participant.hpp"
#include "usv/dds/subscriber.hpp"
#include "usv/dds/topics.hpp"
#include "usv/json/writer.hpp"

namespace usv {
namespace {

std::atomic<bool> g_stop{false};
void requestStop(int) { g_stop = true; }

std::string usage() {
  std::string text =
      "usage: usv_topic [DDS options] list\n"
      "       usv_topic [DDS options] echo TOPIC [--count N] [--timeout S] [--fleet N] [--liveliness]\n"
      "\n"
      "list   prints every topic: name, type, key and QoS profiles.\n"
      "echo   subscribes to TOPIC and prints each sample as one JSON line on stdout.\n"
      "       A late joiner gets the current samples of transient-local topics (states,\n"
      "       status, assignments, paths, the obstacle map); commands are volatile.\n"
      "  --count N    exit after N samples (default 0: run until interrupted)\n"
      "  --timeout S  give up after S seconds (default 0: no limit)\n"
      "  --fleet N    instances to accept on keyed topics (default 64)\n"
      "  --liveliness also print a line {\"liveliness\":\"alive\"|\"lost\",...} whenever a\n"
      "               writer of TOPIC becomes alive or stops being alive (usv/vessel_command:\n"
      "               a writer that neither writes nor asserts for 500 ms is lost; this\n"
      "               requests the real-time contract's 500 ms lease, which lock-step agents\n"
      "               do not offer: their commands are then not shown)\n"
      "Exit status: 0 when --count samples arrived, or on SIGINT/SIGTERM without --count;\n"
      "1 on timeout before --count samples; 2 on bad arguments or DDS set-up errors.\n"
      "\n"
      "Reads: the topic given to echo. Writes: nothing.\n\n";
  text += dds::ddsFlagsHelp();
  text += "\nTopics:\n";
  dds::forEachTopic([&text](auto topic) { text += "  " + std::string(decltype(topic)::kName) + "\n"; });
  return text;
}

struct EchoOptions {
  std::string topic;
  long count = -1;          // -1: unlimited
  double timeout_s = -1.0;  // < 0: unlimited
  std::size_t fleet = 64;
  bool liveliness = false;
};

// `echo TOPIC [flags]`: TOPIC first, then the flags of echoFlags().
cli::CommandLine echoFlags() {
  cli::CommandLine flags("usv_topic echo", "");
  flags.option("count", "N", "exit after N samples", "0")
      .option("timeout", "S", "give up after S seconds", "0")
      .option("fleet", "N", "instances to accept on keyed topics", "64")
      .flag("liveliness", "also print the writers' liveliness changes");
  return flags;
}

EchoOptions parseEcho(const std::vector<std::string>& args) {
  if (args.empty() || args.front().rfind("--", 0) == 0)
    throw cli::UsageError("usv_topic: echo: which TOPIC? (first, before the flags)");
  EchoOptions options;
  options.topic = args.front();
  cli::CommandLine flags = echoFlags();
  std::vector<std::string> rest{"usv_topic echo"};
  rest.insert(rest.end(), args.begin() + 1, args.end());
  flags.parse(rest);
  const long count = flags.integer("count", 0, 1L << 40);
  options.count = count == 0 ? -1 : count;
  const double timeout_s = flags.number("timeout", 0.0, 1e7);
  options.timeout_s = timeout_s == 0.0 ? -1.0 : timeout_s;
  options.fleet = static_cast<std::size_t>(flags.integer("fleet", 1, static_cast<long>(dds::kMaxFleetSize)));
  options.liveliness = flags.has("liveliness");
  return options;
}

std::string livelinessJson(const dds::LivelinessEvent& event) {
  char writer[40] = {};
  for (std::size_t i = 0; i < 16; ++i) {
    std::snprintf(writer + 2 * i, 3, "%02x", static_cast<unsigned>(event.writer.value[i]));
  }
  json::Writer j(json::Layout::kCompact);
  j.beginObject().field("liveliness", event.alive ? "alive" : "lost").field("writer", writer).key("keys").beginArray();
  for (const dds::InstanceKey key : event.keys) j.value(key);
  j.endArray().field("alive_writers", event.alive_writers).field("not_alive_writers", event.not_alive_writers);
  j.endObject();
  return j.str();
}

template <class Topic>
int echo(dds::Participant& participant, const EchoOptions& options) {
  dds::ReaderOptions reader_options;
  std::mutex output_mutex;  // liveliness lines come from a Fast DDS thread
  if (options.liveliness) {
    reader_options.on_liveliness_changed = [&output_mutex](const dds::LivelinessEvent& event) {
      std::lock_guard<std::mutex> lock(output_mutex);
      std::cout << livelinessJson(event) << "\n" << std::flush;
    };
  }
  // Without --liveliness, commands of both time modes: lock-step agents offer no lease.
  reader_options.any_command_writer = !options.liveliness;
  // Secure runs: each vessel's commands are in its own partition; one reader takes them all.
  if (std::is_same_v<Topic, dds::VesselCommandTopic> && participant.secure()) {
    reader_options.partition = dds::kAllVesselCommandPartitions;
  }
  dds::Subscriber<Topic> subscriber(participant, options.fleet, reader_options);
  const auto start = std::chrono::steady_clock::now();
  long printed = 0;
  while (!g_stop) {
    if (options.timeout_s > 0.0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > options.timeout_s) {
      std::cerr << "usv_topic: timeout after " << printed << " samples of " << Topic::kName << "\n";
      return 1;
    }
    subscriber.waitForData(std::chrono::milliseconds(100));
    for (const auto& sample : subscriber.takeAll()) {
      std::lock_guard<std::mutex> lock(output_mutex);
      std::cout << dds::toJson(sample) << "\n" << std::flush;
      if (options.count > 0 && ++printed >= options.count) return 0;
    }
  }
  return options.count > 0 ? 1 : 0;
}

int run(int argc, char** argv) {
  dds::DdsOptions dds_options;
  try {
    dds_options = dds::takeDdsFlags(argc, argv);
  } catch (const std::invalid_argument& error) {
    std::cerr << "usv_topic: " << error.what() << "\n\n" << usage();
    return 2;
  }
  std::vector<std::string> args(argv + 1, argv + argc);
  for (const std::string& arg : args) {
    if (arg == "-h" || arg == "--help") {
      std::cout << usage();
      return 0;
    }
  }
  if (args.empty()) {
    std::cerr << usage();
    return 2;
  }
  const std::string command = args.front();
  args.erase(args.begin());

  if (command == "list") {
    dds::forEachTopic([](auto topic) {
      using Topic = decltype(topic);
      typename Topic::PubSubType type;
      std::cout << Topic::kName << "  type " << type.getName() << "  key " << (Topic::kKeyed ? "vessel_id" : "none")
                << "  writer " << Topic::kWriterProfile << "  reader " << Topic::kReaderProfile << "\n";
    });
    return 0;
  }
  if (command != "echo") {
    std::cerr << "usv_topic: unknown command '" << command << "'\n\n" << usage();
    return 2;
  }

  EchoOptions options;
  try {
    options = parseEcho(args);
  } catch (const cli::UsageError& error) {
    std::cerr << error.what() << "\n\n" << usage();
    return 2;
  }
  std::signal(SIGINT, requestStop);
  std::signal(SIGTERM, requestStop);
  try {
    dds::Participant participant(dds::withDefaultIdentity(dds_options, "tool"), "usv_topic");
    int status = -1;
    dds::forEachTopic([&](auto topic) {
      using Topic = decltype(topic);
      if (status < 0 && options.topic == Topic::kName) status = echo<Topic>(participant, options);
    });
    if (status < 0) {
      std::cerr << "usv_topic: unknown topic '" << options.topic << "' (see usv_topic list)\n";
      status = 2;
    }
    // An orderly leave, unlike the run's processes: a tool run again at once must not take
    // over the shared-memory port of a participant its peers have not yet dropped (the
    // next one would be deaf: deploy/profiles/localhost_udp.xml).
    return status;
  } catch (const std::exception& error) {
    std::cerr << "usv_topic: " << error.what() << "\n";
    return 2;
  }
}

}  // namespace
}  // namespace usv

int main(int argc, char** argv) { return usv::run(argc, argv); }
