#include "usv/dds/vessel_filter.hpp"

#include <cstdlib>
#include <cstring>
#include <string>

#include <fastdds/dds/topic/IContentFilter.hpp>
#include <fastdds/dds/topic/IContentFilterFactory.hpp>

#include "usv/dds/participant.hpp"

namespace usv::dds {
namespace {

// Fast DDS's filter interfaces have no virtual destructors; instances are only ever
// deleted as VesselIdFilter, by the factory below.
#pragma GCC diagnostic ignored "-Wnon-virtual-dtor"

namespace fdds = eprosima::fastdds::dds;
using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;

// CDR encapsulation header (2 bytes of kind, 2 of options), then the first field.
constexpr std::size_t kFirstFieldOffset = 4;

class VesselIdFilter final : public fdds::IContentFilter {
 public:
  explicit VesselIdFilter(std::uint16_t id) : id_(id) {}
  void setId(std::uint16_t id) { id_ = id; }

  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo&, const GUID_t&) const override {
    if (payload.length < kFirstFieldOffset + 2) return false;
    const bool little_endian = (payload.data[1] & 0x01) != 0;  // CDR_LE / PL_CDR_LE
    const std::uint8_t lo = payload.data[kFirstFieldOffset + (little_endian ? 0 : 1)];
    const std::uint8_t hi = payload.data[kFirstFieldOffset + (little_endian ? 1 : 0)];
    return static_cast<std::uint16_t>(lo | (hi << 8)) == id_;
  }

 private:
  std::uint16_t id_;
};

class VesselIdFilterFactory final : public fdds::IContentFilterFactory {
 public:
  ReturnCode_t create_content_filter(const char*, const char*, const fdds::TopicDataType*, const char* expression,
                                     const ParameterSeq& parameters, fdds::IContentFilter*& filter) override {
    // Fast DDS passes a null expression when only the parameters change.
    if (expression != nullptr && std::strcmp(expression, kVesselFilterExpression) != 0) {
      return ReturnCode_t::RETCODE_BAD_PARAMETER;
    }
    if (parameters.length() != 1 || parameters[0] == nullptr) return ReturnCode_t::RETCODE_BAD_PARAMETER;
    char* end = nullptr;
    const unsigned long id = std::strtoul(parameters[0], &end, 10);
    if (end == parameters[0] || *end != '\0' || id == 0 || id > 65535) return ReturnCode_t::RETCODE_BAD_PARAMETER;
    // A non-null instance is ours, handed back to take new parameters.
    if (auto* existing = dynamic_cast<VesselIdFilter*>(filter)) existing->setId(static_cast<std::uint16_t>(id));
    else filter = new VesselIdFilter(static_cast<std::uint16_t>(id));
    return ReturnCode_t::RETCODE_OK;
  }

  ReturnCode_t delete_content_filter(const char*, fdds::IContentFilter* filter) override {
    delete static_cast<VesselIdFilter*>(filter);  // every instance is one of ours
    return ReturnCode_t::RETCODE_OK;
  }
};

}  // namespace

void registerVesselFilter(fdds::DomainParticipant& participant) {
  static VesselIdFilterFactory factory;  // stateless; outlives every participant
  if (participant.register_content_filter_factory(kVesselFilterClass, &factory) != ReturnCode_t::RETCODE_OK) {
    throw DdsError(std::string("cannot register the content filter class ") + kVesselFilterClass);
  }
}

}  // namespace usv::dds
