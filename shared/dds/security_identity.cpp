#include "shared/dds/security_identity.hpp"

#include <openssl/pem.h>
#include <openssl/x509.h>

#include <cstdio>
#include <ctime>
#include <memory>

#include "shared/core/input_error.hpp"

#ifndef RIVERMAP_DDS_SECURITY_PLUGIN_DIR
#define RIVERMAP_DDS_SECURITY_PLUGIN_DIR ""
#endif

namespace rivermap::dds {

const char* const kSecurityFiles[7] = {"identity_ca.pem", "identity.pem",    "identity_key.pem", "permissions_ca.pem",
                                       "governance.p7s",  "permissions.p7s", "crl.pem"};

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
struct CertificateFree {
  void operator()(X509* c) const { X509_free(c); }
};
struct CrlFree {
  void operator()(X509_CRL* c) const { X509_CRL_free(c); }
};

std::unique_ptr<std::FILE, FileCloser> openFile(const std::filesystem::path& path) {
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
  if (!file) throw InputError(path.string() + ": cannot be read (DDS Security identity file)");
  return file;
}

std::unique_ptr<X509, CertificateFree> readCertificate(const std::filesystem::path& path) {
  std::unique_ptr<X509, CertificateFree> certificate(PEM_read_X509(openFile(path).get(), nullptr, nullptr, nullptr));
  if (!certificate) throw InputError(path.string() + ": not a PEM certificate");
  return certificate;
}

std::unique_ptr<X509_CRL, CrlFree> readCrl(const std::filesystem::path& path) {
  std::unique_ptr<X509_CRL, CrlFree> crl(PEM_read_X509_CRL(openFile(path).get(), nullptr, nullptr, nullptr));
  if (!crl) throw InputError(path.string() + ": not a PEM certificate revocation list");
  return crl;
}

std::string utcText(const ASN1_TIME* time) {
  std::tm civil{};
  if (ASN1_TIME_to_tm(time, &civil) != 1) return "(unreadable date)";
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%d %H:%M UTC", &civil);
  return text;
}

std::string utcText(long long unix_s) {
  const std::time_t t = static_cast<std::time_t>(unix_s);
  std::tm civil{};
  gmtime_r(&t, &civil);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%d %H:%M UTC", &civil);
  return text;
}

std::string subjectOf(X509* certificate) {
  char* text = X509_NAME_oneline(X509_get_subject_name(certificate), nullptr, 0);
  std::string subject = text != nullptr ? text : "";
  OPENSSL_free(text);
  return subject;
}

void checkValidityAt(X509* certificate, const std::filesystem::path& path, long long now_unix_s) {
  std::time_t now = static_cast<std::time_t>(now_unix_s);
  if (X509_cmp_time(X509_get0_notBefore(certificate), &now) > 0)
    throw InputError(path.string() + ": the certificate is valid from " + utcText(X509_get0_notBefore(certificate)) +
                     " but this machine's clock says " + utcText(now_unix_s) +
                     ": the clock is not set yet (no GNSS time?). Start rivermap once the clock is right "
                     "(chrony or systemd-timesyncd fed by gpsd), or the shore will refuse this participant.");
  if (X509_cmp_time(X509_get0_notAfter(certificate), &now) < 0)
    throw InputError(path.string() + ": the certificate expired on " + utcText(X509_get0_notAfter(certificate)) +
                     " (clock: " + utcText(now_unix_s) + "); issue a new one: deploy/pki/rivermap-pki rotate PKI NAME");
}

void checkNotRevoked(X509* certificate, const std::filesystem::path& certificate_path,
                     const std::filesystem::path& crl_path) {
  const auto crl = readCrl(crl_path);
  X509_REVOKED* entry = nullptr;
  if (X509_CRL_get0_by_cert(crl.get(), &entry, certificate) == 1)
    throw InputError(certificate_path.string() + ": the certificate is revoked (" + crl_path.string() +
                     "); enrol this participant again");
}

void setProperty(dds_qos_t* qos, const char* name, const std::string& value) { dds_qset_prop(qos, name, value.c_str()); }

std::string fileUri(const std::filesystem::path& path) { return "file:" + std::filesystem::absolute(path).string(); }

std::string pluginPath(const char* library) {
  const std::string dir = RIVERMAP_DDS_SECURITY_PLUGIN_DIR;
  return dir.empty() ? std::string(library) : dir + "/lib" + library + ".so";
}

}  // namespace

SecurityIdentity loadSecurityIdentity(const std::filesystem::path& folder, long long now_unix_s) {
  if (!std::filesystem::is_directory(folder))
    throw InputError(folder.string() + ": no DDS Security identity folder (make one with deploy/pki/rivermap-pki enrol; give it "
                     "with --security or RIVERMAP_SECURITY_DIR; docs/security.md)");
  SecurityIdentity identity;
  identity.folder = folder;
  for (const char* name : kSecurityFiles)
    if (!std::filesystem::exists(identity.file(name)))
      throw InputError(identity.file(name).string() + ": missing from the DDS Security identity folder");
  readCertificate(identity.file("identity_ca.pem"));
  readCertificate(identity.file("permissions_ca.pem"));
  const auto certificate = readCertificate(identity.file("identity.pem"));
  checkValidityAt(certificate.get(), identity.file("identity.pem"), now_unix_s);
  checkNotRevoked(certificate.get(), identity.file("identity.pem"), identity.file("crl.pem"));
  identity.subject = subjectOf(certificate.get());
  return identity;
}

SecurityIdentity loadSecurityIdentity(const std::filesystem::path& folder) {
  return loadSecurityIdentity(folder, static_cast<long long>(std::time(nullptr)));
}

void addSecurityProperties(const SecurityIdentity& identity, dds_qos_t* qos) {
  setProperty(qos, "dds.sec.auth.library.path", pluginPath("dds_security_auth"));
  setProperty(qos, "dds.sec.auth.library.init", "init_authentication");
  setProperty(qos, "dds.sec.auth.library.finalize", "finalize_authentication");
  setProperty(qos, "dds.sec.crypto.library.path", pluginPath("dds_security_crypto"));
  setProperty(qos, "dds.sec.crypto.library.init", "init_crypto");
  setProperty(qos, "dds.sec.crypto.library.finalize", "finalize_crypto");
  setProperty(qos, "dds.sec.access.library.path", pluginPath("dds_security_ac"));
  setProperty(qos, "dds.sec.access.library.init", "init_access_control");
  setProperty(qos, "dds.sec.access.library.finalize", "finalize_access_control");
  setProperty(qos, "dds.sec.auth.identity_ca", fileUri(identity.file("identity_ca.pem")));
  setProperty(qos, "dds.sec.auth.identity_certificate", fileUri(identity.file("identity.pem")));
  setProperty(qos, "dds.sec.auth.private_key", fileUri(identity.file("identity_key.pem")));
  setProperty(qos, "org.eclipse.cyclonedds.sec.auth.crl", fileUri(identity.file("crl.pem")));
  setProperty(qos, "dds.sec.access.permissions_ca", fileUri(identity.file("permissions_ca.pem")));
  setProperty(qos, "dds.sec.access.governance", fileUri(identity.file("governance.p7s")));
  setProperty(qos, "dds.sec.access.permissions", fileUri(identity.file("permissions.p7s")));
}

bool profileEnablesSecurity(const std::string& profile_xml) {
  std::size_t at = 0;
  while (at < profile_xml.size()) {
    const std::size_t comment = profile_xml.find("<!--", at);
    const std::size_t element = profile_xml.find("<Security", at);
    if (element == std::string::npos) return false;
    if (comment == std::string::npos || element < comment) {
      const char next = element + 9 < profile_xml.size() ? profile_xml[element + 9] : '\0';
      if (next == '>' || next == ' ' || next == '\n' || next == '\t' || next == '\r') return true;
      at = element + 9;
      continue;
    }
    const std::size_t close = profile_xml.find("-->", comment + 4);
    if (close == std::string::npos) return false;
    at = close + 3;
  }
  return false;
}

}  // namespace rivermap::dds
