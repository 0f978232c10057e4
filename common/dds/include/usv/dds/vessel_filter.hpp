#pragma once
// A content filter "vessel_id = %0" for the keyed topics, evaluated on the serialized
// sample (vessel_id is the first field of every keyed type of usv.idl), so it needs no
// TypeObject. Registered on every participant of ours, so that our writers filter for
// our readers before sending (writer-side filtering): an agent gets its own assignment
// only, not the whole fleet's.

#include <cstdint>
#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>

namespace usv::dds {

/// The filter class name to pass to create_contentfilteredtopic.
inline constexpr const char* kVesselFilterClass = "USV_VESSEL_ID";
/// The expressions the class accepts. "vessel_id = %0": one parameter, the vessel id.
inline constexpr const char* kVesselFilterExpression = "vessel_id = %0";
/// "vessel_id IN %0": the scenario's ids comma-separated ("1,2,3"), in one or more
/// parameters (Fast DDS sends each in at most 255 characters, 100 parameters). Readers
/// that use it never store a sample for another id (Fast DDS evaluates the filter before
/// the sample takes a slot of the history), so a flood of invented ids cannot take the
/// reader's instances (issue 11).
inline constexpr const char* kVesselSetFilterExpression = "vessel_id IN %0";

/// The parameters of kVesselSetFilterExpression for these ids. Throws std::invalid_argument
/// when they do not fit Fast DDS's 100 parameters (thousands of ids).
std::vector<std::string> vesselSetParameters(const std::vector<std::uint16_t>& ids);

/// Samples of type `type_name` that set filters of this process refused on the reader side
/// (a writer of a participant with the filter class registered drops them before sending:
/// those are never seen, hence never counted).
std::uint64_t samplesRefusedByVesselSet(const std::string& type_name);
/// The ids of those samples since the previous call (the first 1000 of them), to name.
std::vector<std::uint16_t> takeIdsRefusedByVesselSet(const std::string& type_name);

/// Registers the filter class on the participant. Throws DdsError when Fast DDS refuses.
void registerVesselFilter(eprosima::fastdds::dds::DomainParticipant& participant);

}  // namespace usv::dds
