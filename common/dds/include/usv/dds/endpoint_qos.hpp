#pragma once
// QoS of data writers and readers: read from the XML profile by name, then resource
// limits sized in code from the fleet size. Fast DDS's defaults allow 10 instances per
// keyed topic and silently drop the samples of an 11th vessel.

#include <cstddef>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "usv/dds/participant.hpp"

namespace usv::dds {

/// Largest fleet the keyed topics can address (vessel ids are uint16, 1..N).
inline constexpr std::size_t kMaxFleetSize = 65535;
/// Instances allowed beyond the fleet size on keyed topics, so that a stray id (say, from
/// a misconfigured bridge) cannot take the slot of a real vessel.
inline constexpr std::size_t kSpareInstances = 4;

/// Resource limits for one endpoint.
struct ResourceSizing {
  std::size_t max_instances = 1;
  std::size_t max_samples_per_instance = 1;
  std::size_t max_samples = 1;
  std::size_t allocated_samples = 1;
};

/// Keyed topics: fleet_size + kSpareInstances instances; unkeyed topics: one instance.
/// Per instance as many samples as a KEEP_LAST history keeps (KEEP_ALL: the profile's
/// max_samples_per_instance); max_samples = instances * per instance. Samples allocated
/// up front: the profile's allocated_samples, capped at max_samples.
/// Throws std::invalid_argument when a keyed topic gets fleet_size 0 or > kMaxFleetSize.
ResourceSizing sizeResources(bool keyed, std::size_t fleet_size,
                             const eprosima::fastdds::dds::HistoryQosPolicy& history,
                             const eprosima::fastdds::dds::ResourceLimitsQosPolicy& from_profile);

/// Writer QoS of the named profile with resource limits sized for the fleet; with the
/// participant's lossless_writers, KEEP_ALL of depth losslessDepth(fleet_size) for every topic that
/// carries ticks (all but the obstacle map), its first kLosslessDepth samples allocated at the
/// start when `every_tick` (a topic written each tick).
/// Throws DdsError when the profile does not exist.
eprosima::fastdds::dds::DataWriterQos writerQos(detail::ParticipantCore& core, const std::string& profile, bool keyed,
                                                std::size_t fleet_size, bool every_tick = true);

/// Reader QoS of the named profile with resource limits sized for the fleet; with
/// keep_every_sample, KEEP_ALL of depth kLosslessReaderDepth instead of the profile's history.
/// A command reader requests no deadline and no lease in lock-step, or as `any_command_writer`.
eprosima::fastdds::dds::DataReaderQos readerQos(detail::ParticipantCore& core, const std::string& profile, bool keyed,
                                                std::size_t fleet_size, bool keep_every_sample = false,
                                                bool any_command_writer = false);

}  // namespace usv::dds
