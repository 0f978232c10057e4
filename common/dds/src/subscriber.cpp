#include "usv/dds/subscriber.hpp"

#include <cstdio>
#include <optional>

namespace usv::dds {

std::string describeWriter(const WriterId& writer) {
  std::string text;
  char byte[3];
  for (std::size_t i = 0; i < 16; ++i) {
    std::snprintf(byte, sizeof byte, "%02x", writer.value[i]);
    text += byte;
    if (i == 11) text += '.';
  }
  return text;
}

}  // namespace usv::dds

namespace usv::dds::detail {

namespace fdds = eprosima::fastdds::dds;

// A writer that goes away while reported alive is reported lost here when Fast DDS does
// not: it says nothing for a writer it never saw alive (see on_liveliness_changed).
void ReaderMonitor::on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& info) {
  std::optional<LivelinessEvent> lost;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    matched_ = info.current_count > 0 ? static_cast<std::size_t>(info.current_count) : 0;
    if (info.current_count_change < 0) {
      const auto reported = reported_alive_.find(info.last_publication_handle);
      if (reported != reported_alive_.end() && reported->second) {
        lost = livelinessEventLocked(info.last_publication_handle, false);
        --lost->not_alive_writers;  // it is gone, not merely not alive
      }
      reported_alive_.erase(info.last_publication_handle);
      countWritersLocked();
    }
  }
  if (lost && options_.on_liveliness_changed) options_.on_liveliness_changed(*lost);
  if (options_.on_writer_matched && info.current_count_change != 0) {
    options_.on_writer_matched(info.last_publication_handle, info.current_count_change > 0);
  }
  wake();
}

bool ReaderMonitor::acceptKeyLocked(InstanceKey key) {
  if (!options_.accept_key || options_.accept_key(key)) return true;
  ++counters_.foreign_key_samples;
  return false;
}

void ReaderMonitor::on_requested_deadline_missed(fdds::DataReader*, const fdds::RequestedDeadlineMissedStatus& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  counters_.deadline_missed += status.total_count_change;
  const auto key = key_of_instance_.find(status.last_instance_handle);
  if (key != key_of_instance_.end()) counters_.deadline_missed_by_key[key->second] += status.total_count_change;
}

// Fast DDS 2.9.1 can miss a writer's first sample in two windows: BuiltinProtocols::
// addLocalReader matches a new reader with known writers before it adds the reader to the
// WLP (the writer turns alive while no reader is listed to hear it), and StatefulReader::
// matched_writer_add lists a new writer before it adds the writer to the liveliness
// manager (the sample's assertion finds no writer; Fast DDS starts the lease only at the
// next sample or assertion). A sample is a MANUAL_BY_TOPIC writer's liveliness assertion,
// so the first sample of a writer not reported alive reports it (reportWritersAliveBySample),
// and Fast DDS's own "alive" for a writer already reported is not repeated. A writer caught
// in the second window that never writes or asserts again is reported lost only when it
// goes away (on_subscription_matched), not when its lease would have ended.
void ReaderMonitor::on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& status) {
  LivelinessEvent event;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (status.alive_count_change > 0) {
      const auto reported = reported_alive_.find(status.last_publication_handle);
      if (reported != reported_alive_.end() && reported->second) return;
      event = livelinessEventLocked(status.last_publication_handle, true);
    } else if (status.alive_count_change < 0) {
      // Lease expired (not_alive_count grows) or the writer went away while alive.
      event = livelinessEventLocked(status.last_publication_handle, false);
    } else {
      return;  // a not-alive writer was removed: nothing became alive or died
    }
  }
  if (options_.on_liveliness_changed) options_.on_liveliness_changed(event);
  wake();
}

LivelinessEvent ReaderMonitor::livelinessEventLocked(const fdds::InstanceHandle_t& writer, bool alive) {
  LivelinessEvent event;
  event.alive = alive;
  event.writer = writer;
  reported_alive_[writer] = alive;
  const auto keys = keys_of_writer_.find(writer);
  if (keys != keys_of_writer_.end()) event.keys.assign(keys->second.begin(), keys->second.end());
  if (alive) {
    ++counters_.liveliness_alive;
  } else {
    ++counters_.liveliness_lost;
    for (InstanceKey key : event.keys) ++counters_.liveliness_lost_by_key[key];
  }
  countWritersLocked();
  event.alive_writers = counters_.alive_writers;
  event.not_alive_writers = counters_.not_alive_writers;
  return event;
}

void ReaderMonitor::countWritersLocked() {
  counters_.alive_writers = 0;
  counters_.not_alive_writers = 0;
  for (const auto& [writer, alive] : reported_alive_) ++(alive ? counters_.alive_writers : counters_.not_alive_writers);
}

void ReaderMonitor::reportWritersAliveBySample() {
  std::vector<LivelinessEvent> events;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& writer : alive_by_sample_) events.push_back(livelinessEventLocked(writer, true));
    alive_by_sample_.clear();
  }
  if (!options_.on_liveliness_changed) return;
  for (const LivelinessEvent& event : events) options_.on_liveliness_changed(event);
}

void ReaderMonitor::on_sample_rejected(fdds::DataReader*, const fdds::SampleRejectedStatus& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  counters_.samples_rejected = status.total_count;
  counters_.last_rejected_reason = static_cast<std::uint32_t>(status.last_reason);
}

void ReaderMonitor::on_requested_incompatible_qos(fdds::DataReader*,
                                                  const fdds::RequestedIncompatibleQosStatus& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  counters_.incompatible_writers = status.total_count;
  counters_.last_incompatible_policy = status.last_policy_id;
}

void ReaderMonitor::on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  counters_.samples_lost = static_cast<std::uint64_t>(status.total_count);
}

std::size_t ReaderMonitor::matched() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return matched_;
}

bool ReaderMonitor::waitForMatched(std::size_t count, std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return matched_ >= count; });
}

std::uint64_t ReaderMonitor::foreignKeySamples() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_.foreign_key_samples;
}

ReaderCounters ReaderMonitor::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}

void ReaderMonitor::noteSampleLocked(const fdds::SampleInfo& info, InstanceKey key) {
  ++counters_.samples_received;
  key_of_instance_[info.instance_handle] = key;
  keys_of_writer_[info.publication_handle].insert(key);
  if (!options_.on_liveliness_changed) return;
  const auto reported = reported_alive_.find(info.publication_handle);
  if (reported != reported_alive_.end() && reported->second) return;
  reported_alive_[info.publication_handle] = true;  // claimed now, reported after the lock
  alive_by_sample_.push_back(info.publication_handle);
}

fdds::DataReader* createReader(ParticipantCore& core, fdds::TopicDescription& topic, const fdds::DataReaderQos& qos,
                               ReaderMonitor& monitor) {
  fdds::DataReader* reader = core.subscriber().create_datareader(&topic, qos, &monitor, fdds::StatusMask::all());
  if (reader == nullptr) {
    throw DdsError("cannot create the data reader of topic '" + topic.get_name() + "' (" +
                   (core.secure() ? "not granted by the permissions of identity '" + core.options().pki_identity +
                                        "', or inconsistent QoS? "
                                  : std::string("inconsistent QoS? ")) +
                   "Fast DDS logged the reason above)");
  }
  return reader;
}

void deleteReader(ParticipantCore& core, fdds::DataReader* reader) { core.deleteReader(reader); }

}  // namespace usv::dds::detail
