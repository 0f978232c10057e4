#include "usv/dds/options.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <stdexcept>

namespace usv::dds {
namespace {

constexpr const char* kProfileFlag = "--dds-profile";
constexpr const char* kDomainFlag = "--domain";
constexpr const char* kProfileEnv = "USV_DDS_PROFILE";
constexpr const char* kDomainEnv = "USV_DDS_DOMAIN";
constexpr const char* kSecureFlag = "--secure";
constexpr const char* kPkiFlag = "--pki";
constexpr const char* kPkiIdentityFlag = "--pki-identity";
constexpr const char* kPkiEnv = "USV_PKI_DIR";
constexpr const char* kPkiIdentityEnv = "USV_PKI_IDENTITY";

int parseDomainId(const std::string& text, const std::string& origin) {
  const std::string expectation = "expected an integer domain id in 0.." + std::to_string(kMaxDomainId);
  if (text.empty()) throw std::invalid_argument(origin + ": empty value; " + expectation);
  char* end = nullptr;
  errno = 0;
  const long value = std::strtol(text.c_str(), &end, 10);
  if (errno != 0 || end == text.c_str() || *end != '\0' || value < 0 || value > kMaxDomainId) {
    throw std::invalid_argument(origin + ": '" + text + "' is not valid; " + expectation);
  }
  return static_cast<int>(value);
}

// Matches "--flag VALUE" and "--flag=VALUE" at args[i]; advances i past a separate value.
bool matchFlag(const std::vector<std::string>& args, std::size_t& i, const std::string& flag, std::string& value) {
  const std::string& arg = args[i];
  if (arg == flag) {
    if (i + 1 >= args.size()) throw std::invalid_argument(flag + ": missing value");
    value = args[++i];
    return true;
  }
  if (arg.size() > flag.size() && arg.compare(0, flag.size(), flag) == 0 && arg[flag.size()] == '=') {
    value = arg.substr(flag.size() + 1);
    return true;
  }
  return false;
}

}  // namespace

std::string defaultProfileFile() { return USV_DEFAULT_DDS_PROFILE; }

std::string secureProfileFile() {
  const std::string plain = defaultProfileFile();
  const auto slash = plain.find_last_of('/');
  return (slash == std::string::npos ? std::string() : plain.substr(0, slash + 1)) + "secure.xml";
}

DdsOptions withDefaultIdentity(DdsOptions options, const std::string& role_identity) {
  if (options.pki_identity.empty()) options.pki_identity = role_identity;
  return options;
}

std::string vesselCommandPartition(unsigned id) { return "vessel_" + std::to_string(id); }

DdsOptions ddsOptionsFromEnvironment() {
  DdsOptions options;
  options.profile_file = defaultProfileFile();
  if (const char* profile = std::getenv(kProfileEnv); profile != nullptr && *profile != '\0') {
    options.profile_file = profile;
    options.profile_source = kProfileEnv;
  }
  if (const char* domain = std::getenv(kDomainEnv); domain != nullptr && *domain != '\0') {
    options.domain_id = parseDomainId(domain, std::string("environment variable ") + kDomainEnv);
  }
  if (const char* pki = std::getenv(kPkiEnv); pki != nullptr && *pki != '\0') options.pki_dir = pki;
  if (const char* name = std::getenv(kPkiIdentityEnv); name != nullptr && *name != '\0') {
    options.pki_identity = name;
  }
  return options;
}

DdsOptions takeDdsFlags(std::vector<std::string>& args) {
  DdsOptions options = ddsOptionsFromEnvironment();
  std::vector<std::string> rest;
  rest.reserve(args.size());
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string value;
    if (i > 0 && matchFlag(args, i, kProfileFlag, value)) {
      if (value.empty()) throw std::invalid_argument(std::string(kProfileFlag) + ": empty file name");
      options.profile_file = value;
      options.profile_source = kProfileFlag;
    } else if (i > 0 && matchFlag(args, i, kDomainFlag, value)) {
      options.domain_id = parseDomainId(value, kDomainFlag);
    } else if (i > 0 && args[i] == kSecureFlag) {
      options.profile_file = secureProfileFile();
      options.profile_source = kSecureFlag;
    } else if (i > 0 && matchFlag(args, i, kPkiFlag, value)) {
      if (value.empty()) throw std::invalid_argument(std::string(kPkiFlag) + ": empty folder name");
      options.pki_dir = value;
    } else if (i > 0 && matchFlag(args, i, kPkiIdentityFlag, value)) {
      if (value.empty()) throw std::invalid_argument(std::string(kPkiIdentityFlag) + ": empty identity name");
      options.pki_identity = value;
    } else {
      rest.push_back(args[i]);
    }
  }
  args = std::move(rest);
  return options;
}

DdsOptions takeDdsFlags(int& argc, char** argv) {
  std::vector<std::string> args(argv, argv + argc);
  const DdsOptions options = takeDdsFlags(args);
  // Compact argv: the kept arguments are a subsequence of the original ones, in order.
  int kept = 0;
  for (int i = 0; i < argc && static_cast<std::size_t>(kept) < args.size(); ++i) {
    if (args[static_cast<std::size_t>(kept)] == argv[i]) argv[kept++] = argv[i];
  }
  argc = kept;
  argv[argc] = nullptr;
  return options;
}

std::string ddsFlagsHelp() {
  return std::string() +
         "DDS options:\n"
         "  --dds-profile FILE  Fast DDS participant profile XML (env USV_DDS_PROFILE;\n"
         "                      default " +
         defaultProfileFile() +
         ").\n"
         "                      Other profiles: multihost.xml, discovery_server.xml.\n"
         "  --domain N          DDS domain id 0.." +
         std::to_string(kMaxDomainId) +
         " (env USV_DDS_DOMAIN; default 0). Only\n"
         "                      processes on the same domain see each other.\n"
         "  --secure            DDS-Security: same as --dds-profile " +
         secureProfileFile() +
         "\n"
         "  --pki DIR           PKI folder of deploy/pki.sh for a secure profile (env\n"
         "                      USV_PKI_DIR)\n"
         "  --pki-identity NAME this process's identity in the PKI (env USV_PKI_IDENTITY;\n"
         "                      default: the program's role, e.g. world, agent-3, tool)\n";
}

std::string describe(const DdsOptions& options) {
  std::string text = "DDS profile '" + options.participant_profile + "' from " + options.profile_file + " (" +
                     options.profile_source + "), domain " + std::to_string(options.domain_id);
  if (!options.pki_dir.empty()) text += ", PKI " + options.pki_dir + " identity '" + options.pki_identity + "'";
  return text;
}

int losslessDepth(std::size_t fleet_size) {
  const std::size_t scaled = kLosslessDepthPerVessel * fleet_size;
  return scaled > static_cast<std::size_t>(kLosslessDepth) ? static_cast<int>(scaled) : kLosslessDepth;
}

std::chrono::milliseconds losslessHeartbeatPeriod(std::size_t fleet_size) {
  return std::max(kLosslessHeartbeatMin, kLosslessHeartbeatPerVessel * static_cast<long>(fleet_size));
}

}  // namespace usv::dds
