#include "usv/dds/participant.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "usv/dds/topics.hpp"
#include "usv/dds/vessel_filter.hpp"

namespace usv::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::xmlparser::XMLP_ret;
using eprosima::fastrtps::xmlparser::XMLProfileManager;

// Fast DDS keeps every loaded profile in one process-wide table and ignores a second
// definition of a name; remembering which file defined each participant profile turns
// that silent mix-up into an error.
std::mutex g_profiles_mutex;
std::map<std::string, std::string> g_participant_profile_origin;

std::string sourceText(const DdsOptions& options) {
  return options.profile_source == "default" ? std::string("the default profile") : "from " + options.profile_source;
}

bool participantProfileExists(const std::string& name) {
  eprosima::fastrtps::ParticipantAttributes attributes;
  return XMLProfileManager::fillParticipantAttributes(name, attributes, false) == XMLP_ret::XML_OK;
}

std::vector<std::string> missingDataProfiles() {
  std::vector<std::string> missing;
  auto check = [&missing](auto topic) {
    using Topic = decltype(topic);
    eprosima::fastrtps::PublisherAttributes writer;
    if (XMLProfileManager::fillPublisherAttributes(Topic::kWriterProfile, writer, false) != XMLP_ret::XML_OK) {
      missing.push_back(Topic::kWriterProfile);
    }
    eprosima::fastrtps::SubscriberAttributes reader;
    if (XMLProfileManager::fillSubscriberAttributes(Topic::kReaderProfile, reader, false) != XMLP_ret::XML_OK) {
      missing.push_back(Topic::kReaderProfile);
    }
  };
  forEachTopic(check);
  // Several topics share a family profile: report each name once.
  std::sort(missing.begin(), missing.end());
  missing.erase(std::unique(missing.begin(), missing.end()), missing.end());
  return missing;
}

std::string joined(const std::vector<std::string>& items) {
  std::string text;
  for (const std::string& item : items) text += (text.empty() ? "" : ", ") + item;
  return text;
}

void loadXmlFile(const std::filesystem::path& file, const std::string& role) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) {
    throw DdsError(role + " '" + file.string() + "' does not exist or is not a regular file");
  }
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file.string()) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError(role + " '" + file.string() +
                   "' could not be parsed as Fast DDS XML profiles (the XMLPARSER error "
                   "logged above says where)");
  }
}

eprosima::fastrtps::Duration_t toDuration(double seconds) {
  const auto whole = static_cast<std::int32_t>(seconds);
  return eprosima::fastrtps::Duration_t(whole, static_cast<std::uint32_t>((seconds - whole) * 1e9));
}

constexpr const char* kAuthPluginProperty = "dds.sec.auth.plugin";

// The profile names the security plugins (secure.xml); the files of this process's
// identity are per process, so they are set here from --pki / --pki-identity.
bool addSecurityFiles(fdds::DomainParticipantQos& qos, const DdsOptions& options, const std::string& profile_file) {
  auto& properties = qos.properties().properties();
  const bool secure =
      std::any_of(properties.begin(), properties.end(), [](const auto& p) { return p.name() == kAuthPluginProperty; });
  if (!secure) return false;
  const std::string why = "DDS profile '" + profile_file + "' turns DDS-Security on";
  if (options.pki_dir.empty()) {
    throw DdsError(why + " but no PKI folder is given (--pki DIR or USV_PKI_DIR; make one with deploy/pki.sh)");
  }
  if (options.pki_identity.empty()) {
    throw DdsError(why + " but no identity is given (--pki-identity NAME or USV_PKI_IDENTITY)");
  }
  const PkiFiles files = pkiFiles(options.pki_dir, options.pki_identity);
  const std::pair<const char*, const std::string*> wanted[] = {
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", &files.identity_ca},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", &files.identity_certificate},
      {"dds.sec.auth.builtin.PKI-DH.private_key", &files.private_key},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", &files.permissions_ca},
      {"dds.sec.access.builtin.Access-Permissions.governance", &files.governance},
      {"dds.sec.access.builtin.Access-Permissions.permissions", &files.permissions},
  };
  for (const auto& [name, path] : wanted) {
    std::error_code error;
    if (!std::filesystem::is_regular_file(*path, error)) {
      throw DdsError(why + ": PKI file '" + *path + "' of identity '" + options.pki_identity +
                     "' does not exist (PKI folder " + options.pki_dir + "; add the identity with deploy/pki.sh)");
    }
    // Fast DDS takes file URIs only in the form file:///absolute/path.
    properties.emplace_back(name, "file://" + *path);
  }
  return true;
}

}  // namespace

PkiFiles pkiFiles(const std::string& pki_dir, const std::string& name) {
  std::error_code error;
  const std::filesystem::path dir = std::filesystem::absolute(pki_dir, error).lexically_normal();
  const std::filesystem::path own = dir / "identities" / name;
  PkiFiles files;
  files.identity_ca = (dir / "identity_ca.pem").string();
  files.permissions_ca = (dir / "permissions_ca.pem").string();
  files.governance = (dir / "governance.p7s").string();
  files.identity_certificate = (own / "cert.pem").string();
  files.private_key = (own / "key.pem").string();
  files.permissions = (own / "permissions.p7s").string();
  return files;
}

LoadedProfiles loadProfiles(const DdsOptions& options) {
  if (options.profile_file.empty()) {
    throw DdsError("no DDS profile file given (" + sourceText(options) + ")");
  }
  // A DEFAULT_FASTRTPS_PROFILES.xml lying in the working directory would otherwise be
  // loaded first and silently win over ours (first definition of a name wins).
  setenv("SKIP_DEFAULT_XML_FILE", "1", 0);

  std::error_code error;
  const std::filesystem::path participant_file =
      std::filesystem::absolute(options.profile_file, error).lexically_normal();
  const std::string role = "DDS profile file (" + sourceText(options) + ")";

  std::lock_guard<std::mutex> lock(g_profiles_mutex);
  loadXmlFile(participant_file, role);

  LoadedProfiles loaded;
  loaded.participant_file = participant_file.string();
  if (!participantProfileExists(options.participant_profile)) {
    throw DdsError(role + " '" + loaded.participant_file + "' defines no participant profile '" +
                   options.participant_profile + "'");
  }
  const auto origin = g_participant_profile_origin.find(options.participant_profile);
  if (origin != g_participant_profile_origin.end() && origin->second != loaded.participant_file) {
    throw DdsError("participant profile '" + options.participant_profile +
                   "' was already loaded in this process from '" + origin->second +
                   "'; Fast DDS cannot load it again from '" + loaded.participant_file +
                   "' (use one profile file per process)");
  }

  if (!missingDataProfiles().empty()) {
    const std::filesystem::path qos_file =
        options.topics_qos_file.empty() ? participant_file.parent_path() / kTopicsQosFileName
                                        : std::filesystem::absolute(options.topics_qos_file, error).lexically_normal();
    if (!std::filesystem::is_regular_file(qos_file, error)) {
      throw DdsError(role + " '" + loaded.participant_file + "' does not define the data profiles (" +
                     joined(missingDataProfiles()) + ") and the data profile file '" + qos_file.string() +
                     "' does not exist");
    }
    loadXmlFile(qos_file, "DDS data profile file");
    loaded.topics_qos_file = qos_file.string();
    const std::vector<std::string> still_missing = missingDataProfiles();
    if (!still_missing.empty()) {
      throw DdsError("DDS data profile file '" + qos_file.string() + "' lacks the profiles " + joined(still_missing));
    }
  }
  g_participant_profile_origin.emplace(options.participant_profile, loaded.participant_file);
  return loaded;
}

namespace detail {

ParticipantCore::ParticipantCore(const DdsOptions& options, const std::string& name)
    : options_(options), profiles_(loadProfiles(options)) {
  if (options.domain_id < 0 || options.domain_id > kMaxDomainId) {
    throw DdsError("DDS domain id " + std::to_string(options.domain_id) + " is outside 0.." +
                   std::to_string(kMaxDomainId));
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options.participant_profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot read participant profile '" + options.participant_profile + "' from '" +
                   profiles_.participant_file + "'");
  }
  if (!name.empty()) qos.name(name);
  secure_ = addSecurityFiles(qos, options, profiles_.participant_file);
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  if (options.participant_lease_s > 0) discovery.leaseDuration = toDuration(options.participant_lease_s);
  if (options.lease_announcement_s > 0) {
    discovery.leaseDuration_announcementperiod = toDuration(options.lease_announcement_s);
  }
  participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(options.domain_id), qos);
  if (participant_ == nullptr) {
    throw DdsError("cannot create a DDS participant on domain " + std::to_string(options.domain_id) +
                   " from profile '" + options.participant_profile + "' of '" + profiles_.participant_file + "'" +
                   (secure_ ? " with identity '" + options.pki_identity + "' of " + options.pki_dir +
                                  " (certificate, key or signed permissions refused?)"
                            : std::string()) +
                   " (Fast DDS logged the reason above)");
  }
  registerVesselFilter(*participant_);
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw DdsError("cannot create the DDS publisher/subscriber of participant '" + name + "'");
  }
}

void ParticipantCore::withdrawReaders() {
  if (readers_withdrawn_.exchange(true)) return;
  subscriber_->delete_contained_entities();
}

void ParticipantCore::deleteReader(fdds::DataReader* reader) {
  if (reader == nullptr || readers_withdrawn_) return;
  subscriber_->delete_datareader(reader);
}

ParticipantCore::~ParticipantCore() {
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic& ParticipantCore::topic(const std::string& topic_name, fdds::TopicDataType* (*make_type)()) {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  if (fdds::TopicDescription* existing = participant_->lookup_topicdescription(topic_name)) {
    if (auto* topic = dynamic_cast<fdds::Topic*>(existing)) return *topic;
    throw DdsError("'" + topic_name + "' exists in this participant but is not a topic");
  }
  fdds::TypeSupport type(make_type());
  const std::string type_name = type.get_type_name();
  if (participant_->find_type(type_name).empty() && type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot register DDS type '" + type_name + "' for topic '" + topic_name + "'");
  }
  fdds::Topic* topic = participant_->create_topic(topic_name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw DdsError("cannot create DDS topic '" + topic_name + "'");
  return *topic;
}

fdds::ContentFilteredTopic& ParticipantCore::filteredTopic(const std::string& topic_name, const std::string& expression,
                                                           const std::vector<std::string>& parameters) {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  std::string name = topic_name + "|" + expression;
  for (const std::string& p : parameters) name += "|" + p;
  if (fdds::TopicDescription* existing = participant_->lookup_topicdescription(name)) {
    if (auto* filtered = dynamic_cast<fdds::ContentFilteredTopic*>(existing)) return *filtered;
  }
  auto* related = dynamic_cast<fdds::Topic*>(participant_->lookup_topicdescription(topic_name));
  if (related == nullptr) throw DdsError("content filter on '" + topic_name + "' before the topic exists");
  fdds::ContentFilteredTopic* filtered =
      participant_->create_contentfilteredtopic(name, related, expression, parameters, kVesselFilterClass);
  if (filtered == nullptr) {
    throw DdsError("cannot create the content filter '" + expression + "' on topic '" + topic_name + "'");
  }
  return *filtered;
}

}  // namespace detail

Participant::Participant(const DdsOptions& options, const std::string& name)
    : core_(std::make_shared<detail::ParticipantCore>(options, name)) {}

void endProcessWithoutTeardown(int status) {
  std::fflush(nullptr);
  std::_Exit(status);
}

}  // namespace usv::dds
