#pragma once
// Subscriber<Topic>: the one typed data reader of the project, for every topic of
// topics.hpp. Samples are taken by the listener as they arrive into a queue (takeAll) and
// a latest-per-key table (latest); waitForData blocks on a condition variable. Status
// counters and an optional liveliness callback expose what Fast DDS reports.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <vector>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "usv/dds/endpoint_qos.hpp"
#include "usv/dds/participant.hpp"
#include "usv/dds/topics.hpp"
#include "usv/dds/vessel_filter.hpp"
#include "usv/dds/wake_signal.hpp"

namespace usv::dds {

/// A remote writer as a reader sees it (Fast DDS instance handle of its GUID).
using WriterId = eprosima::fastdds::dds::InstanceHandle_t;
/// The writer's GUID as text (prefix.entity, hex), to name it in logs and results.
std::string describeWriter(const WriterId& writer);

/// A sample with the writer that sent it.
template <class Sample>
struct Received {
  Sample sample;
  WriterId writer;
};

/// A matched writer became alive, or stopped being alive (its liveliness lease expired,
/// or it was deleted or its participant vanished while alive).
struct LivelinessEvent {
  bool alive = false;
  /// The writer concerned (Fast DDS instance handle of its GUID).
  eprosima::fastdds::dds::InstanceHandle_t writer;
  /// Instance keys (vessel ids) this writer has published so far; empty if none yet.
  std::vector<InstanceKey> keys;
  std::int32_t alive_writers = 0;      ///< matched writers now alive
  std::int32_t not_alive_writers = 0;  ///< matched writers now not alive
};

/// What a reader has been told by Fast DDS since it was created.
struct ReaderCounters {
  std::uint64_t samples_received = 0;      ///< valid samples taken
  std::uint64_t samples_lost = 0;          ///< never received (gaps in reliable delivery)
  std::uint64_t samples_rejected = 0;      ///< refused for resource limits
  std::uint32_t last_rejected_reason = 0;  ///< Fast DDS SampleRejectedStatusKind
  std::uint64_t deadline_missed = 0;       ///< requested deadline missed, all instances
  std::uint64_t liveliness_lost = 0;       ///< writers that stopped being alive
  std::uint64_t liveliness_alive = 0;      ///< writers that became alive
  std::int32_t alive_writers = 0;
  std::int32_t not_alive_writers = 0;
  std::uint64_t incompatible_writers = 0;      ///< writers not matched for a QoS conflict
  std::uint32_t last_incompatible_policy = 0;  ///< Fast DDS QosPolicyId_t
  std::uint64_t queue_overflow = 0;            ///< samples dropped: takeAll() not called in time
  std::uint64_t foreign_key_samples = 0;       ///< samples dropped by ReaderOptions::accept_key
  std::map<InstanceKey, std::uint64_t> deadline_missed_by_key;
  std::map<InstanceKey, std::uint64_t> liveliness_lost_by_key;
};

struct ReaderOptions {
  /// Called from a Fast DDS thread whenever a writer's liveliness changes. Keep it short;
  /// it must not delete the Subscriber.
  std::function<void(const LivelinessEvent&)> on_liveliness_changed;
  /// Samples kept for takeAll(); beyond it the oldest are dropped (queue_overflow). A
  /// reader that only uses latest() sets 0: nothing is queued.
  std::size_t queue_limit = 1024;
  /// Notified on every sample, match change and liveliness change: a thread waiting on
  /// several readers blocks on one signal.
  std::shared_ptr<WakeSignal> wake;
  /// Called from a Fast DDS thread when a writer matches (true) or goes away (false: it was
  /// deleted, or its participant left or lost its lease).
  std::function<void(const WriterId&, bool matched)> on_writer_matched;
  /// Keep every sample in the reader's history (KEEP_ALL, depth kLosslessReaderDepth) until the
  /// listener has taken it, instead of the profile's KEEP_LAST: a recorder that must miss
  /// nothing. With the writers' lossless mode, a slow reader then slows the writer.
  bool keep_every_sample = false;
  /// When set, samples whose key it refuses are dropped before they are stored (and
  /// counted as foreign_key_samples): a stray id cannot take a slot of the tables.
  std::function<bool(InstanceKey)> accept_key;
  /// A DDS content filter on the topic (e.g. "vessel_id = %0" with {"2"}): matching
  /// writers drop the other samples before sending them (Fast DDS writer-side filtering),
  /// so that a reader gets only its vessels' samples.
  std::string content_filter;
  std::vector<std::string> content_filter_parameters;
  /// DDS partition (or pattern, e.g. kAllVesselCommandPartitions) of the reader; empty: the
  /// default partition. Secure runs put each vessel's command writers in its own partition.
  std::string partition;
  /// usv/vessel_command only: request neither the deadline nor the liveliness lease of the
  /// real-time contract, so that the command writers of both time modes match (lock-step
  /// agents offer neither): an observer such as `usv_topic echo`.
  bool any_command_writer = false;
};

namespace detail {

/// Non-typed part of a reader: status callbacks, counters, match tracking, and the
/// instance/writer -> key tables that attribute deadline and liveliness events to keys.
class ReaderMonitor : public eprosima::fastdds::dds::DataReaderListener {
 public:
  explicit ReaderMonitor(ReaderOptions options) : options_(std::move(options)) {}
  bool keepsEverySample() const { return options_.keep_every_sample; }

  void on_subscription_matched(eprosima::fastdds::dds::DataReader* reader,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& info) override;
  void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader* reader,
                                    const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& status) override;
  void on_liveliness_changed(eprosima::fastdds::dds::DataReader* reader,
                             const eprosima::fastdds::dds::LivelinessChangedStatus& status) override;
  void on_sample_rejected(eprosima::fastdds::dds::DataReader* reader,
                          const eprosima::fastdds::dds::SampleRejectedStatus& status) override;
  void on_requested_incompatible_qos(eprosima::fastdds::dds::DataReader* reader,
                                     const eprosima::fastdds::dds::RequestedIncompatibleQosStatus& status) override;
  void on_sample_lost(eprosima::fastdds::dds::DataReader* reader,
                      const eprosima::fastdds::dds::SampleLostStatus& status) override;

  std::size_t matched() const;
  bool waitForMatched(std::size_t count, std::chrono::milliseconds timeout);
  ReaderCounters counters() const;
  std::uint64_t foreignKeySamples() const;

 protected:
  /// Book-keeping of one valid sample; call with mutex_ held.
  void noteSampleLocked(const eprosima::fastdds::dds::SampleInfo& info, InstanceKey key);
  void noteOverflowLocked() { ++counters_.queue_overflow; }
  /// Reports, outside mutex_, the writers that noteSampleLocked() found alive by their
  /// samples before Fast DDS said so (see on_liveliness_changed in subscriber.cpp).
  void reportWritersAliveBySample();
  /// False (and counted) when ReaderOptions::accept_key refuses the key.
  bool acceptKeyLocked(InstanceKey key);
  std::size_t queueLimit() const { return options_.queue_limit; }
  void wake(bool notify_shared = true) {
    changed_.notify_all();
    if (options_.wake && notify_shared) options_.wake->notify();
  }

  mutable std::mutex mutex_;
  std::condition_variable changed_;

 private:
  ReaderOptions options_;
  std::size_t matched_ = 0;
  ReaderCounters counters_;
  std::map<eprosima::fastdds::dds::InstanceHandle_t, InstanceKey> key_of_instance_;
  std::map<eprosima::fastdds::dds::InstanceHandle_t, std::set<InstanceKey>> keys_of_writer_;
  /// Liveliness as reported to options_.on_liveliness_changed: true alive, false lost.
  std::map<eprosima::fastdds::dds::InstanceHandle_t, bool> reported_alive_;
  std::vector<eprosima::fastdds::dds::InstanceHandle_t> alive_by_sample_;
  LivelinessEvent livelinessEventLocked(const eprosima::fastdds::dds::InstanceHandle_t& writer, bool alive);
  void countWritersLocked();
};

eprosima::fastdds::dds::DataReader* createReader(ParticipantCore& core, eprosima::fastdds::dds::TopicDescription& topic,
                                                 const eprosima::fastdds::dds::DataReaderQos& qos,
                                                 ReaderMonitor& monitor);
void deleteReader(ParticipantCore& core, eprosima::fastdds::dds::DataReader* reader);

}  // namespace detail

template <class Topic>
class Subscriber {
 public:
  using Sample = typename Topic::Type;
  /// Whether a sample wakes ReaderOptions::wake (see the constructor).
  using WakeFor = std::function<bool(const Sample&)>;

  /// Creates the reader of Topic::kName on the participant. fleet_size sizes the
  /// instances of keyed topics (ignored for unkeyed ones). When `wake_for` is given, a
  /// delivery none of whose samples it returns true for does not notify options.wake
  /// (match and liveliness changes always do, and waitForData() sees every sample): the
  /// lock-step world, through an AnswerGate, wakes once per tick instead of once per
  /// command. It runs on a Fast DDS thread with the reader's lock held: keep it short.
  /// Throws DdsError or std::invalid_argument.
  Subscriber(Participant& participant, std::size_t fleet_size, ReaderOptions options = {}, WakeFor wake_for = {})
      : core_(participant.core()), listener_(std::make_unique<Listener>(options, std::move(wake_for))) {
    eprosima::fastdds::dds::TopicDescription* topic = &core_->topic(Topic::kName, &makeType);
    if (!options.content_filter.empty()) {
      topic = &core_->filteredTopic(Topic::kName, options.content_filter, options.content_filter_parameters);
    }
    const bool keep_every_sample = listener_->keepsEverySample();
    auto qos = readerQos(*core_, Topic::kReaderProfile, Topic::kKeyed, fleet_size, keep_every_sample,
                         options.any_command_writer);
    if (!options.partition.empty()) qos.properties().properties().emplace_back("partitions", options.partition);
    reader_ = detail::createReader(*core_, *topic, qos, *listener_);
    type_name_ = reader_->type().get_type_name();
  }

  ~Subscriber() { detail::deleteReader(*core_, reader_); }
  Subscriber(const Subscriber&) = delete;
  Subscriber& operator=(const Subscriber&) = delete;

  /// Every sample received since the previous call, oldest first.
  std::vector<Sample> takeAll() {
    std::vector<Sample> samples;
    for (auto& received : listener_->takeQueued()) samples.push_back(std::move(received.sample));
    return samples;
  }
  /// Same, with the writer of each sample.
  std::vector<Received<Sample>> takeAllWithWriters() { return listener_->takeQueued(); }

  /// The newest sample of the instance (vessel id on keyed topics; 0 otherwise), if any
  /// has been received. Independent of takeAll().
  std::optional<Sample> latest(InstanceKey key = 0) const { return listener_->latest(key); }

  /// The newest sample of every instance received so far.
  std::map<InstanceKey, Sample> latestByKey() const { return listener_->latestByKey(); }

  /// Waits until takeAll() has something to return (with queue_limit 0: until a sample
  /// newer than the previous call arrived); false on timeout.
  bool waitForData(std::chrono::milliseconds timeout) { return listener_->waitForQueued(timeout); }

  /// Writers currently matched.
  std::size_t matchedPublishers() const { return listener_->matched(); }
  /// Waits until at least `count` writers are matched; false on timeout.
  bool waitForMatched(std::size_t count, std::chrono::milliseconds timeout) {
    return listener_->waitForMatched(count, timeout);
  }

  ReaderCounters counters() const { return listener_->counters(); }
  /// Samples dropped by ReaderOptions::accept_key so far (cheaper than counters()).
  std::uint64_t foreignKeySamples() const { return listener_->foreignKeySamples(); }
  /// Samples of this topic's type refused by kVesselSetFilterExpression filters of this
  /// process (before they were stored).
  std::uint64_t vesselSetRefusals() const { return samplesRefusedByVesselSet(type_name_); }
  /// The ids of those samples since the previous call (the first 1000), to name them.
  std::vector<InstanceKey> takeVesselSetRefusedIds() { return takeIdsRefusedByVesselSet(type_name_); }
  eprosima::fastdds::dds::DataReader& native() { return *reader_; }

 private:
  static eprosima::fastdds::dds::TopicDataType* makeType() { return new typename Topic::PubSubType(); }

  class Listener : public detail::ReaderMonitor {
   public:
    Listener(ReaderOptions options, WakeFor wake_for)
        : detail::ReaderMonitor(std::move(options)), wake_for_(std::move(wake_for)) {}

    // Fast DDS thread: take everything available so no sample waits for the user.
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
      Sample sample;
      eprosima::fastdds::dds::SampleInfo info;
      bool any = false;
      bool notify_shared = false;
      while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;  // instance state change only, no data
        const InstanceKey key = Topic::keyOf(sample);
        std::lock_guard<std::mutex> lock(mutex_);
        if (!acceptKeyLocked(key)) continue;
        noteSampleLocked(info, key);
        any = true;
        // Asked for every sample, never short-circuited: a gate notes what it is shown.
        const bool wakes = !wake_for_ || wake_for_(sample);
        notify_shared = notify_shared || wakes;
        unseen_ = true;
        if (queueLimit() == 0) {
          latest_[key] = std::move(sample);
          continue;
        }
        latest_[key] = sample;
        if (queue_.size() >= queueLimit()) {
          queue_.pop_front();
          noteOverflowLocked();
        }
        queue_.push_back(Received<Sample>{std::move(sample), info.publication_handle});
      }
      reportWritersAliveBySample();
      if (any) wake(notify_shared);
    }

    std::vector<Received<Sample>> takeQueued() {
      std::lock_guard<std::mutex> lock(mutex_);
      std::vector<Received<Sample>> taken(std::make_move_iterator(queue_.begin()),
                                          std::make_move_iterator(queue_.end()));
      queue_.clear();
      return taken;
    }

    bool waitForQueued(std::chrono::milliseconds timeout) {
      std::unique_lock<std::mutex> lock(mutex_);
      if (queueLimit() > 0) return changed_.wait_for(lock, timeout, [this] { return !queue_.empty(); });
      const bool arrived = changed_.wait_for(lock, timeout, [this] { return unseen_; });
      unseen_ = false;
      return arrived;
    }

    std::optional<Sample> latest(InstanceKey key) const {
      std::lock_guard<std::mutex> lock(mutex_);
      const auto found = latest_.find(key);
      if (found == latest_.end()) return std::nullopt;
      return found->second;
    }

    std::map<InstanceKey, Sample> latestByKey() const {
      std::lock_guard<std::mutex> lock(mutex_);
      return latest_;
    }

   private:
    const WakeFor wake_for_;
    bool unseen_ = false;  // queue_limit 0: a sample arrived since the last waitForData
    std::deque<Received<Sample>> queue_;
    std::map<InstanceKey, Sample> latest_;
  };

  std::shared_ptr<detail::ParticipantCore> core_;
  std::unique_ptr<Listener> listener_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::string type_name_;
};

}  // namespace usv::dds
