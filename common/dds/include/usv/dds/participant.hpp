#pragma once
// The participant factory: loads the XML profiles, then creates one DomainParticipant from
// the named participant profile. Publisher<T> and Subscriber<T> are created on it.

#include <atomic>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include "usv/dds/options.hpp"

namespace usv::dds {

/// Start-up failure of the DDS layer (bad profile file, missing profile, entity creation
/// refused). The message names the file, profile or topic concerned.
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Ends the process with `status` at once, leaving its DDS participant to the operating
/// system: call when the process's work is done and its own files are closed (tools and bridges too:
/// a peer's orderly leave is what triggers the race in the others). Why: Fast
/// DDS 2.9.1 aborts (assertion at PDP.cpp:1140) when a peer's lease check fires while that
/// peer's orderly leave is being processed (remove_remote_participant clears the proxy
/// after cancelling its timer, which may already be waiting for the lock). Dozens of
/// participants leaving together at the end of a run, on a loaded machine, hit that race
/// and turn a good run into a crash. A participant that leaves silently triggers no such
/// removal in its peers: they are ending too, or see its lease run out.
/// The price: until the peers' lease runs out, the next participant on this host may take
/// the silent one's shared-memory port and receive nothing (deploy/profiles/localhost_udp.xml):
/// fine at the end of a run; a process that is replaced mid-run must restart on UDP only.
[[noreturn]] void endProcessWithoutTeardown(int status);

/// What loadProfiles() read.
struct LoadedProfiles {
  std::string participant_file;  ///< absolute path of the participant profile file
  std::string topics_qos_file;   ///< absolute path of the data profile file, empty when the
                                 ///< participant file defines the data profiles itself
};

/// Name of the file holding the data writer/reader profiles, looked for in the directory
/// of the participant profile file when that file does not define them itself.
inline constexpr const char* kTopicsQosFileName = "topics_qos.xml";

/// Loads options.profile_file into Fast DDS (before any default QoS is read), and, if the
/// data profiles of the topic registry are not defined there, topics_qos.xml from the same
/// directory. Checks that the participant profile and every data profile exist.
/// Throws DdsError naming the file for a missing or unparsable file or missing profiles.
/// Fast DDS keeps profiles per process: one process can use only one participant profile
/// file per participant profile name (a second, different file is refused).
LoadedProfiles loadProfiles(const DdsOptions& options);

/// Files of one identity in a PKI folder made by deploy/pki.sh.
struct PkiFiles {
  std::string identity_ca, identity_certificate, private_key;
  std::string permissions_ca, governance, permissions;
};
/// The PKI files of identity `name` in `pki_dir` (absolute paths; not checked).
PkiFiles pkiFiles(const std::string& pki_dir, const std::string& name);

namespace detail {

/// The Fast DDS entities of one participant, shared by the participant handle and every
/// endpoint created on it, so that endpoints may outlive the Participant object.
class ParticipantCore {
 public:
  ParticipantCore(const DdsOptions& options, const std::string& name);
  ~ParticipantCore();
  ParticipantCore(const ParticipantCore&) = delete;
  ParticipantCore& operator=(const ParticipantCore&) = delete;

  eprosima::fastdds::dds::DomainParticipant& participant() { return *participant_; }
  eprosima::fastdds::dds::Publisher& publisher() { return *publisher_; }
  eprosima::fastdds::dds::Subscriber& subscriber() { return *subscriber_; }
  const DdsOptions& options() const { return options_; }
  const LoadedProfiles& profiles() const { return profiles_; }
  /// The profile turned DDS-Security on (secure.xml): authenticated, access-controlled,
  /// encrypted; command writers then live in per-vessel partitions.
  bool secure() const { return secure_; }

  /// The topic of that name, created (and its type registered) on first use. `make_type`
  /// allocates the generated type support; ownership passes to Fast DDS.
  eprosima::fastdds::dds::Topic& topic(const std::string& topic_name,
                                       eprosima::fastdds::dds::TopicDataType* (*make_type)());
  /// A content-filtered view of a topic created before with topic(), with the vessel id
  /// filter class (vessel_filter.hpp); one per distinct expression and parameters.
  eprosima::fastdds::dds::ContentFilteredTopic& filteredTopic(const std::string& topic_name,
                                                              const std::string& expression,
                                                              const std::vector<std::string>& parameters);

  /// Deletes every reader of this participant (Participant::withdrawReaders).
  void withdrawReaders();
  /// Deletes one reader, unless withdrawReaders() already did.
  void deleteReader(eprosima::fastdds::dds::DataReader* reader);

 private:
  DdsOptions options_;
  LoadedProfiles profiles_;
  bool secure_ = false;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex topics_mutex_;
  std::atomic<bool> readers_withdrawn_{false};
};

}  // namespace detail

/// One DDS participant per process (or per simulated agent in tests).
class Participant {
 public:
  /// Loads the profiles (see loadProfiles) and creates the participant on
  /// options.domain_id from options.participant_profile; `name` shows up in discovery
  /// tools. Throws DdsError.
  explicit Participant(const DdsOptions& options, const std::string& name = "usv");

  const DdsOptions& options() const { return core_->options(); }
  const LoadedProfiles& profiles() const { return core_->profiles(); }
  int domainId() const { return options().domain_id; }
  bool secure() const { return core_->secure(); }
  eprosima::fastdds::dds::DomainParticipant& native() { return core_->participant(); }

  std::shared_ptr<detail::ParticipantCore> core() const { return core_; }

  /// Deletes every reader of this participant now, at the end of a process's work and
  /// before its own writers wait for acknowledgments: each deletion is announced, so the
  /// peers' writers stop waiting for acknowledgments from a reader that is leaving. A
  /// process that ends without DDS teardown (endProcessWithoutTeardown) otherwise stays
  /// matched until its participant lease runs out, and every peer's final
  /// waitForAcknowledgments ran into its timeout (2 s each, at the end of every run). The
  /// Subscriber objects stay valid but receive nothing more (native() must not be used).
  void withdrawReaders() { core_->withdrawReaders(); }

 private:
  std::shared_ptr<detail::ParticipantCore> core_;
};

}  // namespace usv::dds
