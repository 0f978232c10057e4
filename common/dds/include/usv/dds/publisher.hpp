#pragma once
// Publisher<Topic>: the one typed data writer of the project, for every topic of
// topics.hpp. QoS comes from the topic's writer profile; resource limits from the fleet.

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>

#include "usv/dds/endpoint_qos.hpp"
#include "usv/dds/participant.hpp"
#include "usv/dds/wake_signal.hpp"

namespace usv::dds {

/// Longest a write() of a lossless writer waits for a slow reader to acknowledge before it
/// gives up (counted in writes_failed). A dead reader is unmatched after its participant's
/// lease, which must be shorter.
inline constexpr std::chrono::seconds kLosslessWriteLimit{120};
/// While such a write waits, it says so on stderr this often, naming the topic: a run that
/// stands still shows why (a stopped, starved or deaf reader) long before any timeout.
inline constexpr std::chrono::seconds kLosslessWaitNotice{10};

/// How long a lossless write waits, and how often it says so (tests shorten both).
struct LosslessWaitLimits {
  std::chrono::milliseconds give_up = kLosslessWriteLimit;
  std::chrono::milliseconds notice_every = kLosslessWaitNotice;
};

/// What a writer has been told by Fast DDS since it was created.
struct WriterCounters {
  std::uint64_t writes_failed = 0;             ///< write() calls Fast DDS refused
  std::uint64_t writes_delayed = 0;            ///< lossless writes that waited for a slow reader
  std::uint64_t deadline_missed = 0;           ///< offered deadline missed (any instance)
  std::uint64_t liveliness_lost = 0;           ///< lease expired before write/assert
  std::uint64_t incompatible_readers = 0;      ///< readers that did not match for a QoS conflict
  std::uint32_t last_incompatible_policy = 0;  ///< Fast DDS QosPolicyId_t of the last conflict
};

namespace detail {

/// Non-typed part of a writer: match tracking and status counters.
class WriterMonitor : public eprosima::fastdds::dds::DataWriterListener {
 public:
  explicit WriterMonitor(std::shared_ptr<WakeSignal> wake = nullptr) : wake_(std::move(wake)) {}
  void on_publication_matched(eprosima::fastdds::dds::DataWriter* writer,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& info) override;
  void on_offered_deadline_missed(eprosima::fastdds::dds::DataWriter* writer,
                                  const eprosima::fastdds::dds::OfferedDeadlineMissedStatus& status) override;
  void on_offered_incompatible_qos(eprosima::fastdds::dds::DataWriter* writer,
                                   const eprosima::fastdds::dds::OfferedIncompatibleQosStatus& status) override;
  void on_liveliness_lost(eprosima::fastdds::dds::DataWriter* writer,
                          const eprosima::fastdds::dds::LivelinessLostStatus& status) override;

  void noteWriteFailed();
  void noteWriteDelayed();
  void setWaitLimits(LosslessWaitLimits limits);
  LosslessWaitLimits waitLimits() const;
  std::size_t matched() const;
  bool waitForMatched(std::size_t count, std::chrono::milliseconds timeout);
  WriterCounters counters() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable matched_changed_;
  std::size_t matched_ = 0;
  WriterCounters counters_;
  LosslessWaitLimits wait_limits_;
  std::shared_ptr<WakeSignal> wake_;
};

/// Writes through Fast DDS; a lossless (KEEP_ALL) writer whose history is full waits,
/// retrying, until the slowest reader has acknowledged (up to the monitor's wait limits:
/// kLosslessWriteLimit, with a line on stderr every kLosslessWaitNotice).
bool writeSample(eprosima::fastdds::dds::DataWriter& writer, void* sample, WriterMonitor& monitor);

/// Creates the writer of `topic_name` with `qos` and the monitor as listener.
eprosima::fastdds::dds::DataWriter* createWriter(ParticipantCore& core, eprosima::fastdds::dds::Topic& topic,
                                                 const eprosima::fastdds::dds::DataWriterQos& qos,
                                                 WriterMonitor& monitor);
void deleteWriter(ParticipantCore& core, eprosima::fastdds::dds::DataWriter* writer);

}  // namespace detail

template <class Topic>
class Publisher {
 public:
  using Sample = typename Topic::Type;

  /// Creates the writer of Topic::kName on the participant. fleet_size sizes the
  /// instances of keyed topics (ignored for unkeyed ones). Throws DdsError or
  /// std::invalid_argument.
  /// `wake`, if given, is notified whenever a reader matches or goes away.
  /// `partition`, if not empty, puts the writer in that DDS partition (e.g. a vessel's
  /// command partition in a secure run, vesselCommandPartition): it then matches only
  /// readers of that partition.
  Publisher(Participant& participant, std::size_t fleet_size, std::shared_ptr<WakeSignal> wake = nullptr,
            const std::string& partition = {})
      : core_(participant.core()), monitor_(std::make_unique<detail::WriterMonitor>(std::move(wake))) {
    auto& topic = core_->topic(Topic::kName, &makeType);
    auto qos = writerQos(*core_, Topic::kWriterProfile, Topic::kKeyed, fleet_size, Topic::kEveryTick);
    // Fast DDS 2.9 endpoint partitions: the "partitions" property (';'-separated), checked
    // by access control like the publisher's partition QoS.
    if (!partition.empty()) qos.properties().properties().emplace_back("partitions", partition);
    writer_ = detail::createWriter(*core_, topic, qos, *monitor_);
  }

  ~Publisher() { detail::deleteWriter(*core_, writer_); }
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  /// Publishes the sample (and, for MANUAL_BY_TOPIC liveliness, asserts the writer
  /// alive). Returns false, and counts it, when Fast DDS refuses it.
  bool write(const Sample& sample) {
    // Fast DDS takes a non-const pointer but does not modify the sample.
    return detail::writeSample(*writer_, const_cast<Sample*>(&sample), *monitor_);
  }

  /// Proves the writer alive without writing (MANUAL_BY_TOPIC liveliness). A command
  /// writer that waits longer than its lease (500 ms) between writes must call this.
  bool assertLiveliness() { return writer_->assert_liveliness() == ReturnCode_t::RETCODE_OK; }

  /// Readers currently matched.
  std::size_t matchedSubscribers() const { return monitor_->matched(); }
  /// Waits until at least `count` readers are matched; false on timeout.
  bool waitForMatched(std::size_t count, std::chrono::milliseconds timeout) {
    return monitor_->waitForMatched(count, timeout);
  }
  /// Waits until every matched reliable reader has acknowledged every sample (e.g. the
  /// final RunStatus before exiting); false on timeout.
  bool waitForAcknowledgments(std::chrono::milliseconds timeout) {
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
    const eprosima::fastrtps::Duration_t limit(static_cast<int32_t>(ns / 1000000000),
                                               static_cast<uint32_t>(ns % 1000000000));
    return writer_->wait_for_acknowledgments(limit) == ReturnCode_t::RETCODE_OK;
  }
  /// Same, until `deadline`: several writers that wait one after the other share one bound.
  bool waitForAcknowledgmentsUntil(std::chrono::steady_clock::time_point deadline) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    return waitForAcknowledgments(std::max(left, std::chrono::milliseconds(0)));
  }

  WriterCounters counters() const { return monitor_->counters(); }
  /// How long a lossless write waits for a slow reader, and how often it says so.
  void setLosslessWaitLimits(LosslessWaitLimits limits) { monitor_->setWaitLimits(limits); }
  eprosima::fastdds::dds::DataWriter& native() { return *writer_; }

 private:
  static eprosima::fastdds::dds::TopicDataType* makeType() { return new typename Topic::PubSubType(); }

  std::shared_ptr<detail::ParticipantCore> core_;
  std::unique_ptr<detail::WriterMonitor> monitor_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

}  // namespace usv::dds
