#include "usv/dds/vessel_filter.hpp"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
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

// Refusal counters of the set filters, by type name: the filters are made by Fast DDS
// through the factory, which knows the type but not the reader.
struct Refusals {
  std::atomic<std::uint64_t> count{0};
  std::mutex mutex;
  std::vector<std::uint16_t> ids;  // not yet taken, at most kMaxKeptIds
  static constexpr std::size_t kMaxKeptIds = 1000;
  void note(std::uint16_t id) {
    ++count;
    const std::lock_guard<std::mutex> lock(mutex);
    if (ids.size() < kMaxKeptIds) ids.push_back(id);
  }
};
struct RefusalCounters {
  std::mutex mutex;
  std::map<std::string, std::shared_ptr<Refusals>> by_type;
  std::shared_ptr<Refusals> of(const std::string& type_name) {
    const std::lock_guard<std::mutex> lock(mutex);
    auto& refusals = by_type[type_name];
    if (!refusals) refusals = std::make_shared<Refusals>();
    return refusals;
  }
};
RefusalCounters& refusalCounters() {
  static RefusalCounters counters;
  return counters;
}

// One id ("vessel_id = %0") or a set ("vessel_id IN %0"), read from the serialized sample.
class VesselIdFilter final : public fdds::IContentFilter {
 public:
  VesselIdFilter(std::vector<std::uint16_t> ids, std::shared_ptr<Refusals> refused) : refused_(std::move(refused)) {
    setIds(std::move(ids));
  }
  bool isSet() const { return refused_ != nullptr; }
  void setIds(std::vector<std::uint16_t> ids) {
    std::sort(ids.begin(), ids.end());
    ids_ = std::move(ids);
  }

  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo&, const GUID_t&) const override {
    if (payload.length < kFirstFieldOffset + 2) return false;
    const bool little_endian = (payload.data[1] & 0x01) != 0;  // CDR_LE / PL_CDR_LE
    const std::uint8_t lo = payload.data[kFirstFieldOffset + (little_endian ? 0 : 1)];
    const std::uint8_t hi = payload.data[kFirstFieldOffset + (little_endian ? 1 : 0)];
    const auto id = static_cast<std::uint16_t>(lo | (hi << 8));
    const bool relevant = std::binary_search(ids_.begin(), ids_.end(), id);
    if (!relevant && refused_) refused_->note(id);
    return relevant;
  }

 private:
  std::vector<std::uint16_t> ids_;
  std::shared_ptr<Refusals> refused_;  // set filters only
};

bool parseId(const char* text, std::uint16_t& id) {
  char* end = nullptr;
  const unsigned long value = std::strtoul(text, &end, 10);
  if (end == text || *end != '\0' || value == 0 || value > 65535) return false;
  id = static_cast<std::uint16_t>(value);
  return true;
}

bool parseIdList(const char* text, std::vector<std::uint16_t>& ids) {
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    std::uint16_t id = 0;
    if (!parseId(item.c_str(), id)) return false;
    ids.push_back(id);
  }
  return !ids.empty();
}

class VesselIdFilterFactory final : public fdds::IContentFilterFactory {
 public:
  ReturnCode_t create_content_filter(const char*, const char* type_name, const fdds::TopicDataType*,
                                     const char* expression, const ParameterSeq& parameters,
                                     fdds::IContentFilter*& filter) override {
    auto* existing = dynamic_cast<VesselIdFilter*>(filter);
    // Fast DDS passes a null expression when only the parameters change.
    bool set = false;
    if (expression != nullptr) {
      set = std::strcmp(expression, kVesselSetFilterExpression) == 0;
      if (!set && std::strcmp(expression, kVesselFilterExpression) != 0) return ReturnCode_t::RETCODE_BAD_PARAMETER;
    }
    if (parameters.length() == 0) return ReturnCode_t::RETCODE_BAD_PARAMETER;
    if (expression == nullptr && existing != nullptr) set = existing->isSet();
    if (!set && parameters.length() != 1) return ReturnCode_t::RETCODE_BAD_PARAMETER;
    std::vector<std::uint16_t> ids;
    for (decltype(parameters.length()) i = 0; i < parameters.length(); ++i) {
      if (parameters[i] == nullptr || !parseIdList(parameters[i], ids)) return ReturnCode_t::RETCODE_BAD_PARAMETER;
    }
    if (!set && ids.size() != 1) return ReturnCode_t::RETCODE_BAD_PARAMETER;
    // A non-null instance is ours, handed back to take new parameters.
    if (existing != nullptr) {
      existing->setIds(std::move(ids));
    } else {
      filter = new VesselIdFilter(std::move(ids), set ? refusalCounters().of(type_name) : nullptr);
    }
    return ReturnCode_t::RETCODE_OK;
  }

  ReturnCode_t delete_content_filter(const char*, fdds::IContentFilter* filter) override {
    delete static_cast<VesselIdFilter*>(filter);  // every instance is one of ours
    return ReturnCode_t::RETCODE_OK;
  }
};

}  // namespace

std::vector<std::string> vesselSetParameters(const std::vector<std::uint16_t>& ids) {
  constexpr std::size_t kMaxParameterLength = 250;  // Fast DDS: 255 characters each
  constexpr std::size_t kMaxParameters = 100;       // Fast DDS: 100 parameters
  std::vector<std::string> parameters;
  for (std::uint16_t id : ids) {
    const std::string item = std::to_string(id);
    if (parameters.empty() || parameters.back().size() + 1 + item.size() > kMaxParameterLength)
      parameters.emplace_back();
    parameters.back() += (parameters.back().empty() ? "" : ",") + item;
  }
  if (parameters.size() > kMaxParameters) {
    throw std::invalid_argument("vessel id filter: " + std::to_string(ids.size()) + " ids do not fit " +
                                std::to_string(kMaxParameters) + " filter parameters");
  }
  return parameters;
}

std::uint64_t samplesRefusedByVesselSet(const std::string& type_name) {
  return refusalCounters().of(type_name)->count.load();
}

std::vector<std::uint16_t> takeIdsRefusedByVesselSet(const std::string& type_name) {
  const std::shared_ptr<Refusals> refusals = refusalCounters().of(type_name);
  const std::lock_guard<std::mutex> lock(refusals->mutex);
  std::vector<std::uint16_t> ids;
  ids.swap(refusals->ids);
  return ids;
}

void registerVesselFilter(fdds::DomainParticipant& participant) {
  static VesselIdFilterFactory factory;  // stateless; outlives every participant
  if (participant.register_content_filter_factory(kVesselFilterClass, &factory) != ReturnCode_t::RETCODE_OK) {
    throw DdsError(std::string("cannot register the content filter class ") + kVesselFilterClass);
  }
}

}  // namespace usv::dds
