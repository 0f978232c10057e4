#include "usv/dds/endpoint_qos.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <stdexcept>

#include "usv/dds/topics.hpp"

namespace usv::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;

int32_t toLimit(std::size_t value) {
  return static_cast<int32_t>(std::min<std::size_t>(value, std::numeric_limits<int32_t>::max()));
}

std::size_t fromLimit(int32_t value, std::size_t fallback) {
  return value > 0 ? static_cast<std::size_t>(value) : fallback;
}

void apply(const ResourceSizing& sizing, fdds::ResourceLimitsQosPolicy& limits) {
  limits.max_instances = toLimit(sizing.max_instances);
  limits.max_samples_per_instance = toLimit(sizing.max_samples_per_instance);
  limits.max_samples = toLimit(sizing.max_samples);
  limits.allocated_samples = toLimit(sizing.allocated_samples);
}

/// No deadline, AUTOMATIC liveliness with an infinite lease: what lock-step command endpoints
/// use (leases and deadlines decide nothing there).
template <class Qos>
void withoutDeadlineAndLease(Qos& qos) {
  qos.deadline().period = eprosima::fastrtps::c_TimeInfinite;
  qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  qos.liveliness().lease_duration = eprosima::fastrtps::c_TimeInfinite;
}

}  // namespace

ResourceSizing sizeResources(bool keyed, std::size_t fleet_size, const fdds::HistoryQosPolicy& history,
                             const fdds::ResourceLimitsQosPolicy& from_profile) {
  if (keyed && (fleet_size == 0 || fleet_size > kMaxFleetSize)) {
    throw std::invalid_argument("fleet size " + std::to_string(fleet_size) + " is outside 1.." +
                                std::to_string(kMaxFleetSize));
  }
  ResourceSizing sizing;
  sizing.max_instances = keyed ? fleet_size + kSpareInstances : 1;
  sizing.max_samples_per_instance = history.kind == fdds::KEEP_LAST_HISTORY_QOS
                                        ? fromLimit(history.depth, 1)
                                        : fromLimit(from_profile.max_samples_per_instance, 1);
  sizing.max_samples = sizing.max_instances * sizing.max_samples_per_instance;
  sizing.allocated_samples = std::min(fromLimit(from_profile.allocated_samples, 1), sizing.max_samples);
  return sizing;
}

fdds::DataWriterQos writerQos(detail::ParticipantCore& core, const std::string& profile, bool keyed,
                              std::size_t fleet_size, bool every_tick) {
  fdds::DataWriterQos qos;
  if (core.publisher().get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("data writer profile '" + profile + "' is not defined (loaded from '" +
                   core.profiles().participant_file + "')");
  }
  // The map is one sample; reports are measurements, where only the newest counts.
  const bool carries_ticks = profile != profiles::kMapWriter && profile != profiles::kReportWriter;
  if (core.options().lossless_writers && carries_ticks) {
    qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    qos.resource_limits().max_samples_per_instance = losslessDepth(fleet_size);
    const auto period_ns = std::chrono::nanoseconds(losslessHeartbeatPeriod(fleet_size)).count();
    auto& times = qos.reliable_writer_qos().times;
    if (times.heartbeatPeriod.to_ns() > period_ns) {
      times.heartbeatPeriod = eprosima::fastrtps::Duration_t(static_cast<int32_t>(period_ns / 1'000'000'000),
                                                             static_cast<uint32_t>(period_ns % 1'000'000'000));
      // A sample is not sent again on a NACK within one period of its sending: Fast DDS then
      // runs each reader's suppression timer once a period, not after every write (on the
      // event thread, beside the tick): 3 vessels 12-20 %, 12 vessels 9 % faster. Above 20
      // vessels (the profile's period) it stays off: 48 vessels were 5 % slower with it.
      times.nackSupressionDuration = times.heartbeatPeriod;
    }
  } else if (carries_ticks && qos.history().kind == fdds::KEEP_LAST_HISTORY_QOS) {
    qos.history().depth = std::max(qos.history().depth, kRealTimeWriterDepth);
  }
  apply(sizeResources(keyed, fleet_size, qos.history(), qos.resource_limits()), qos.resource_limits());
  if (core.options().lossless_writers && carries_ticks && every_tick) {
    // The history fills with the first losslessDepth writes and keeps its samples; grown a
    // sample at a time (each payload at the type's bound), the first 128 ticks of 3 vessels
    // took 0.74 ms instead of 0.55. kLosslessDepth samples at start (2.4 MB for the fleet
    // state, whose bound is 256 vessels) cover a single instance of a small fleet.
    qos.resource_limits().allocated_samples =
        std::max(qos.resource_limits().allocated_samples,
                 std::min(qos.resource_limits().max_samples, static_cast<int32_t>(kLosslessDepth)));
  }
  // Writer-side content filtering (the world's and the recorder's vessel-id filters on
  // commands): one filter per reader.
  if (keyed) {
    qos.writer_resource_limits().reader_filters_allocation.maximum =
        static_cast<std::size_t>(fleet_size + kSpareInstances + 8);
  }
  if (core.options().lock_step && profile == profiles::kCommandWriter) {
    // Nobody in lock-step requests them (section 6 of docs/topics.md), and each write
    // restarted both timers: at 48 vessels 7-8 % of a tick (docs/performance.md).
    withoutDeadlineAndLease(qos);
  }
  // A writer that filters for nobody sends every sample; the readers' filters drop them.
  if (!core.options().writer_side_filters) qos.writer_resource_limits().reader_filters_allocation.maximum = 0;
  return qos;
}

fdds::DataReaderQos readerQos(detail::ParticipantCore& core, const std::string& profile, bool keyed,
                              std::size_t fleet_size, bool keep_every_sample, bool any_command_writer) {
  fdds::DataReaderQos qos;
  if (core.subscriber().get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("data reader profile '" + profile + "' is not defined (loaded from '" +
                   core.profiles().participant_file + "')");
  }
  if ((core.options().lock_step || any_command_writer) && profile == profiles::kCommandReader) {
    // Measured (docs/performance.md): per command, the lease and deadline timers cost the
    // world's event thread two wake-ups and its receive thread the liveliness heartbeats.
    withoutDeadlineAndLease(qos);
  }
  if (keep_every_sample) {
    qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    qos.resource_limits().max_samples_per_instance = kLosslessReaderDepth;
  }
  apply(sizeResources(keyed, fleet_size, qos.history(), qos.resource_limits()), qos.resource_limits());
  return qos;
}

}  // namespace usv::dds
