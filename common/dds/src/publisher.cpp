#include "usv/dds/publisher.hpp"

#include <iostream>

namespace usv::dds::detail {

namespace fdds = eprosima::fastdds::dds;

void WriterMonitor::on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& info) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    matched_ = info.current_count > 0 ? static_cast<std::size_t>(info.current_count) : 0;
  }
  matched_changed_.notify_all();
  if (wake_) wake_->notify();
}

void WriterMonitor::on_offered_deadline_missed(fdds::DataWriter*, const fdds::OfferedDeadlineMissedStatus& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  counters_.deadline_missed = status.total_count;
}

void WriterMonitor::on_offered_incompatible_qos(fdds::DataWriter*, const fdds::OfferedIncompatibleQosStatus& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  counters_.incompatible_readers = status.total_count;
  counters_.last_incompatible_policy = status.last_policy_id;
}

void WriterMonitor::on_liveliness_lost(fdds::DataWriter*, const fdds::LivelinessLostStatus& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  counters_.liveliness_lost = status.total_count;
}

void WriterMonitor::noteWriteFailed() {
  std::lock_guard<std::mutex> lock(mutex_);
  ++counters_.writes_failed;
}

void WriterMonitor::noteWriteDelayed() {
  std::lock_guard<std::mutex> lock(mutex_);
  ++counters_.writes_delayed;
}

void WriterMonitor::setWaitLimits(LosslessWaitLimits limits) {
  std::lock_guard<std::mutex> lock(mutex_);
  wait_limits_ = limits;
}

LosslessWaitLimits WriterMonitor::waitLimits() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return wait_limits_;
}

namespace {
long long secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration_cast<std::chrono::seconds>(std::chrono::steady_clock::now() - start).count();
}
}  // namespace

bool writeSample(fdds::DataWriter& writer, void* sample, WriterMonitor& monitor) {
  const auto history_full = [&writer](ReturnCode_t result) {
    return result == ReturnCode_t::RETCODE_TIMEOUT && writer.get_qos().history().kind == fdds::KEEP_ALL_HISTORY_QOS;
  };
  // Each attempt blocks in Fast DDS for the profile's max_blocking_time.
  const auto started = std::chrono::steady_clock::now();
  ReturnCode_t result = writer.write(sample, fdds::HANDLE_NIL);
  if (result == ReturnCode_t::RETCODE_OK) return true;
  if (history_full(result)) {
    // A slow reader holds the lossless history full: wait for it, and say so while waiting.
    monitor.noteWriteDelayed();
    const LosslessWaitLimits limits = monitor.waitLimits();
    auto next_notice = started + limits.notice_every;
    for (;;) {
      result = writer.write(sample, fdds::HANDLE_NIL);
      const auto now = std::chrono::steady_clock::now();
      if (result == ReturnCode_t::RETCODE_OK) {
        if (now >= started + limits.notice_every) {
          std::cerr << writer.get_topic()->get_name() << ": the write went through after " << secondsSince(started)
                    << " s" << std::endl;
        }
        return true;
      }
      if (!history_full(result)) break;
      if (now >= started + limits.give_up) {
        std::cerr << writer.get_topic()->get_name() << ": gave up a write after " << secondsSince(started)
                  << " s: this sample is lost to every reader (a matched reader never acknowledged)" << std::endl;
        break;
      }
      if (now >= next_notice) {
        std::cerr << writer.get_topic()->get_name() << ": a write has waited " << secondsSince(started)
                  << " s for a matched reader to acknowledge the writer's whole history (a stopped, starved or "
                     "deaf reader; docs/topics.md section 6); it gives up after "
                  << std::chrono::duration_cast<std::chrono::seconds>(limits.give_up).count() << " s" << std::endl;
        next_notice = now + limits.notice_every;
      }
    }
  }
  monitor.noteWriteFailed();
  return false;
}

std::size_t WriterMonitor::matched() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return matched_;
}

bool WriterMonitor::waitForMatched(std::size_t count, std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  return matched_changed_.wait_for(lock, timeout, [&] { return matched_ >= count; });
}

WriterCounters WriterMonitor::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}

fdds::DataWriter* createWriter(ParticipantCore& core, fdds::Topic& topic, const fdds::DataWriterQos& qos,
                               WriterMonitor& monitor) {
  fdds::DataWriter* writer = core.publisher().create_datawriter(&topic, qos, &monitor, fdds::StatusMask::all());
  if (writer == nullptr) {
    throw DdsError("cannot create the data writer of topic '" + topic.get_name() + "' (" +
                   (core.secure() ? "not granted by the permissions of identity '" + core.options().pki_identity +
                                        "', or inconsistent QoS? "
                                  : std::string("inconsistent QoS? ")) +
                   "Fast DDS logged the reason above)");
  }
  return writer;
}

void deleteWriter(ParticipantCore& core, fdds::DataWriter* writer) {
  if (writer == nullptr) return;
  core.publisher().delete_datawriter(writer);
}

}  // namespace usv::dds::detail
