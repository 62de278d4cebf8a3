#pragma once
// A participant's DDS Security identity (docs/security.md): the folder that `deploy/pki/rivermap-pki enrol`
// writes, checked before Cyclone sees it, so that a boat whose clock is not set yet, an expired or revoked
// certificate, or a missing file is reported in words instead of as a participant that cannot be created.
#include <dds/dds.h>

#include <filesystem>
#include <string>

namespace rivermap::dds {

struct SecurityIdentity {
  std::filesystem::path folder;
  std::string subject;  ///< the certificate's subject, e.g. "CN=boat-1,OU=boat,O=rivermap"
  std::filesystem::path file(const char* name) const { return folder / name; }
};

/// The files an identity folder holds (all are required).
extern const char* const kSecurityFiles[7];

/// Reads and checks the folder: every file present, the certificate and the CRL readable, the clock within
/// the certificate's validity, the certificate not in the CRL. Throws InputError naming the file and why.
SecurityIdentity loadSecurityIdentity(const std::filesystem::path& folder);

/// The same check at `now_unix_s` (tests; the clock check says what the clock said).
SecurityIdentity loadSecurityIdentity(const std::filesystem::path& folder, long long now_unix_s);

/// Sets the DDS Security properties (the builtin plugins and the identity's files) on a participant QoS.
void addSecurityProperties(const SecurityIdentity& identity, dds_qos_t* participant_qos);

/// True when a Cyclone configuration turns DDS Security on (a <Security> element outside comments): such a
/// profile needs an identity.
bool profileEnablesSecurity(const std::string& profile_xml);

}  // namespace rivermap::dds
