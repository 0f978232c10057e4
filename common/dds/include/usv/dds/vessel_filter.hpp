#pragma once
// A content filter "vessel_id = %0" for the keyed topics, evaluated on the serialized
// sample (vessel_id is the first field of every keyed type of usv.idl), so it needs no
// TypeObject. Registered on every participant of ours, so that our writers filter for
// our readers before sending (writer-side filtering): an agent gets its own assignment
// only, not the whole fleet's.

#include <fastdds/dds/domain/DomainParticipant.hpp>

namespace usv::dds {

/// The filter class name to pass to create_contentfilteredtopic.
inline constexpr const char* kVesselFilterClass = "USV_VESSEL_ID";
/// The only expression the class accepts; its one parameter is the vessel id.
inline constexpr const char* kVesselFilterExpression = "vessel_id = %0";

/// Registers the filter class on the participant. Throws DdsError when Fast DDS refuses.
void registerVesselFilter(eprosima::fastdds::dds::DomainParticipant& participant);

}  // namespace usv::dds
