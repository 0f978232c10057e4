#pragma once
// Where a process finds its DDS configuration: the participant profile file and the
// domain id. Every process fills DdsOptions the same way, in this order of precedence:
//   1. command-line flags  --dds-profile FILE  and  --domain N
//   2. environment         USV_DDS_PROFILE     and  USV_DDS_DOMAIN
//   3. defaults            deploy/profiles/localhost.xml of the source tree, domain 0
// --secure is short for --dds-profile deploy/profiles/secure.xml. A profile that turns on
// DDS-Security (secure.xml) also needs a PKI folder made by deploy/pki.sh (--pki DIR, env
// USV_PKI_DIR) and the name of this process's identity in it (--pki-identity NAME, env
// USV_PKI_IDENTITY; each program defaults it from its role, e.g. agent-3; docs/security.md).

#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

namespace usv::dds {

/// Largest domain id Fast DDS can map to UDP ports with the standard port parameters.
inline constexpr int kMaxDomainId = 232;

struct DdsOptions {
  /// Participant profile XML (see docs/deploy.md). Relative paths are taken from the
  /// current directory.
  std::string profile_file;
  /// Where profile_file came from, for error messages: "--dds-profile", "USV_DDS_PROFILE"
  /// or "default".
  std::string profile_source = "default";
  /// DDS domain id, 0..kMaxDomainId. Processes only see each other on the same domain;
  /// parallel runs on one host use different domains.
  int domain_id = 0;
  /// Name of the participant profile inside profile_file.
  std::string participant_profile = "usv.participant";
  /// Data writer/reader profile file used when profile_file does not define the data
  /// profiles itself; empty: topics_qos.xml in the directory of profile_file.
  std::string topics_qos_file;
  /// Participant lease and its announcement period, seconds, overriding the profile's
  /// when > 0 (see forTimeMode in usv/node/time_mode.hpp).
  double participant_lease_s = 0.0;
  double lease_announcement_s = 0.0;
  /// State and command writers keep every sample until each reliable reader has it
  /// (KEEP_ALL with flow control, depth losslessDepth(fleet)) instead of the profile's KEEP_LAST:
  /// lock-step runs, where a slow recorder must slow the run down, never miss a tick.
  bool lossless_writers = false;
  /// The run is lock-step, where liveliness leases and deadlines decide nothing (a starved
  /// or stopped process misses them without being dead; docs/topics.md section 6): this
  /// participant's command readers request neither, so any reliable command writer matches
  /// and Fast DDS runs no lease or deadline timer per received command. Writers keep the
  /// profile's offer, so readers that do request them still match.
  bool lock_step = false;
  /// This participant's writers drop samples a filtering reader does not want before
  /// sending them (Fast DDS writer-side content filtering). A stranger or a bridge that
  /// must reach the readers' own filters (usv_forge, usv_bridge_probe) sets false to send
  /// everything, as another DDS implementation would.
  bool writer_side_filters = true;
  /// PKI folder made by deploy/pki.sh (identity and permissions CAs, governance, one
  /// folder per identity); used only when the profile turns DDS-Security on.
  std::string pki_dir;
  /// Name of this process's identity in pki_dir (identities/NAME/); empty: the program's
  /// role default (withDefaultIdentity).
  std::string pki_identity;
};

/// The secure profile (DDS-Security), deploy/profiles/secure.xml of the source tree.
std::string secureProfileFile();

/// `options` with pki_identity set to `role_identity` when neither --pki-identity nor
/// USV_PKI_IDENTITY named one (e.g. "world", "agent-3", "tool").
DdsOptions withDefaultIdentity(DdsOptions options, const std::string& role_identity);

/// The DDS partition of vessel `id`'s command writers in a secure run ("vessel_<id>"): only
/// identity agent-<id> / bridge-<id> may publish there (deploy/pki.sh's permissions).
std::string vesselCommandPartition(unsigned id);
/// Partition pattern a reader of every vessel's commands uses in a secure run.
inline constexpr const char* kAllVesselCommandPartitions = "vessel_*";

/// Samples per instance a lossless writer or reader holds: before write() waits for
/// acknowledgments, kLosslessDepthPerVessel x fleet size, at least kLosslessDepth. Measured
/// (docs/performance.md): Fast DDS 2.9 searches a writer's history linearly on every
/// acknowledgment, so 1000 cost 3 vessels half their speed, while 128 stalled 48 vessels
/// for seconds waiting for acknowledgments.
inline constexpr int kLosslessDepth = 128;
inline constexpr int kLosslessDepthPerVessel = 20;
int losslessDepth(std::size_t fleet_size);
/// Longest heartbeat period of a lossless writer. Its KEEP_ALL + TRANSIENT_LOCAL history
/// stays full, so each write drops the sample losslessDepth writes old, which every reader
/// must have acknowledged; readers acknowledge when a heartbeat asks them. A history that
/// lasts less than one period makes the writer wait for the next heartbeat: with the
/// profiles' 100 ms, 3 vessels (128 ticks in about 50 ms) stood still for up to 30 ms every
/// 128 ticks, a third of their run (docs/performance.md). kLosslessHeartbeatPerVessel x fleet
/// size, at least kLosslessHeartbeatMin: three times the history's span at 3 vessels' fastest
/// ticks, while a large fleet (whose history lasts seconds) keeps the profile's period and its
/// fewer acknowledgments.
std::chrono::milliseconds losslessHeartbeatPeriod(std::size_t fleet_size);
inline constexpr std::chrono::milliseconds kLosslessHeartbeatPerVessel{5};
inline constexpr std::chrono::milliseconds kLosslessHeartbeatMin{10};
/// Samples per instance a real-time state or command writer keeps (KEEP_LAST): what a
/// reliable reader can still get repaired once it missed a send. At 1 the next tick's
/// write replaced a sample before a busy recorder had it (gpsd_hunt, 4 of ~1800 samples
/// lost): 20 covers a second at the 20 Hz step the scenarios use. Writers never wait.
inline constexpr int kRealTimeWriterDepth = 20;
/// Samples per instance a reader that keeps every sample may hold. Costs nothing while the
/// listener drains it; it only has to outlast a burst (a late joiner's backlog of up to
/// losslessDepth samples of every instance, plus what arrives meanwhile).
inline constexpr int kLosslessReaderDepth = 4096;

/// The profile file used when neither --dds-profile nor USV_DDS_PROFILE is given.
std::string defaultProfileFile();

/// Options from the environment (USV_DDS_PROFILE, USV_DDS_DOMAIN) over the defaults.
/// Throws std::invalid_argument for a malformed USV_DDS_DOMAIN.
DdsOptions ddsOptionsFromEnvironment();

/// Removes --dds-profile FILE, --secure, --pki DIR, --pki-identity NAME (and their =VALUE
/// forms), --domain N and --domain=N from the
/// arguments (args[0], the program name, is left alone) and returns the options, with
/// the environment and defaults filling what the flags do not give. The other arguments
/// keep their order for the process's own parser. Throws std::invalid_argument naming
/// the flag for a missing or malformed value.
DdsOptions takeDdsFlags(std::vector<std::string>& args);

/// Same on argc/argv, which are compacted in place (argv[argc] stays nullptr).
DdsOptions takeDdsFlags(int& argc, char** argv);

/// Lines describing the two flags and their environment fallbacks, for a --help text.
std::string ddsFlagsHelp();

/// One-line description of the options, e.g. for a start-up log line.
std::string describe(const DdsOptions& options);

}  // namespace usv::dds
