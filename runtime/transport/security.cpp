#include "runtime/transport/security.hpp"

#include <fmt/format.h>

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>

#include <algorithm>
#include <memory>

#include "runtime/protocol/exit_status.hpp"
#include "runtime/protocol/peers.hpp"
#include "runtime/protocol/topics.hpp"

namespace barsim::dds {

std::string security_role(Role role, int id) {
  if (role == Role::kLauncher) return "monitor";  // barsim run's participant
  std::string name = role_name(role, id);         // "agent 1" -> "agent1"
  name.erase(std::remove(name.begin(), name.end(), ' '), name.end());
  return name;
}

SecurityFiles security_files(const std::filesystem::path& dir, std::string_view role) {
  if (std::find(kSecurityRoles.begin(), kSecurityRoles.end(), role) == kSecurityRoles.end()) {
    throw UsageError(fmt::format("--security: no identity for a role \"{}\": expected one of {}", role,
                                 fmt::join(kSecurityRoles, ", ")));
  }
  const std::filesystem::path own = dir / std::string(role);
  SecurityFiles f{dir / "identity_ca.pem", dir / "permissions_ca.pem", dir / "governance.p7s", own / "cert.pem",
                  own / "key.pem",         own / "permissions.p7s"};
  for (const auto* p :
       {&f.identity_ca, &f.permissions_ca, &f.governance, &f.certificate, &f.private_key, &f.permissions}) {
    std::error_code error;
    if (!std::filesystem::is_regular_file(*p, error)) {
      throw UsageError(fmt::format("--security {}: {} is missing; make the directory with barsim security init",
                                   dir.string(), p->string()));
    }
  }
  return f;
}

const std::vector<RoleTopics>& role_topics() {
  // Every process publishes its status and reads the run info and the statuses (runtime/process/node.cpp).
  static const std::vector<RoleTopics> table = [] {
    const std::string_view status = kStatusTopic.name, run = kRunTopic.name;
    std::vector<RoleTopics> t{
        {"plant",
         {kStateTopic.name, kTrajectoryTopic.name, kProgressTopic.name, kAssignmentTopic.name, kIncidentTopic.name,
          kReportTopic.name, status},
         {kCommand1Topic.name, kCommand2Topic.name, kGrantTopic.name, kDisturbanceTopic.name, kRecordedTopic.name, run,
          status}},
        // each agent its own vehicle's commands and measurements only
        {"agent1", {kCommand1Topic.name, kMeasurement1Topic.name}, {}},
        {"agent2", {kCommand2Topic.name, kMeasurement2Topic.name}, {}},
        {"supervisor",
         {kRunTopic.name, kSetpointTopic.name, kDisturbanceTopic.name, kGrantTopic.name, status},
         {kProgressTopic.name, run, status}},
        {"recorder",
         {kRecordedTopic.name, status},
         {kTrajectoryTopic.name, kIncidentTopic.name, kReportTopic.name, kVehicleTopic.name, kProgressTopic.name, run,
          status}},
        {"monitor",
         {},
         {kStatusTopic.name, kProgressTopic.name, kMeasurement1Topic.name, kMeasurement2Topic.name, run}},
    };
    for (RoleTopics* agent : {&t[1], &t[2]}) {
      agent->publish.insert(agent->publish.end(), {kVehicleTopic.name, kReportTopic.name, status});
      agent->subscribe = {kStateTopic.name, kSetpointTopic.name, kGrantTopic.name, kAssignmentTopic.name, run, status};
    }
    return t;
  }();
  return table;
}

namespace {

template <typename T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Certificate = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

/// OpenSSL's first queued error, as text ("" if none), and the queue cleared.
std::string openssl_error() {
  const unsigned long code = ERR_get_error();
  ERR_clear_error();
  if (code == 0) return "";
  char text[256];
  ERR_error_string_n(code, text, sizeof text);
  return fmt::format(" ({})", text);
}

Bio open_file(const std::filesystem::path& path) {
  Bio bio(BIO_new_file(path.c_str(), "r"));
  if (!bio) throw UsageError(fmt::format("DDS Security: cannot read {}{}", path.string(), openssl_error()));
  return bio;
}

Certificate read_certificate(const std::filesystem::path& path) {
  Certificate c(PEM_read_bio_X509(open_file(path).get(), nullptr, nullptr, nullptr));
  if (!c) throw UsageError(fmt::format("DDS Security: {} is not a PEM certificate{}", path.string(), openssl_error()));
  return c;
}

std::string time_text(const ASN1_TIME* t) {
  Bio out(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(out.get(), t);
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<size_t>(n));
}

/// The certificate is valid now.
void check_validity(const X509* c, const std::filesystem::path& path) {
  if (X509_cmp_current_time(X509_get0_notBefore(c)) > 0) {
    throw UsageError(
        fmt::format("DDS Security: the certificate {} is not valid before {}: check the clocks, or make "
                    "new identities with barsim security init",
                    path.string(), time_text(X509_get0_notBefore(c))));
  }
  if (X509_cmp_current_time(X509_get0_notAfter(c)) < 0) {
    throw UsageError(
        fmt::format("DDS Security: the certificate {} expired on {}: make new identities with barsim "
                    "security init (docs/security.md, \"Rotating identities\")",
                    path.string(), time_text(X509_get0_notAfter(c))));
  }
}

/// The S/MIME document is signed by the CA and unchanged since.
void check_signed(const std::filesystem::path& document, const std::filesystem::path& ca_path, X509* ca) {
  BIO* content = nullptr;
  const Bio in = open_file(document);
  Pkcs7 p7(SMIME_read_PKCS7(in.get(), &content));
  Bio content_owner(content);
  if (!p7) {
    throw UsageError(
        fmt::format("DDS Security: {} is not an S/MIME signed document{}", document.string(), openssl_error()));
  }
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1) {
    throw UsageError(
        fmt::format("DDS Security: the signature of {} does not verify against the permissions CA {}: "
                    "the document was changed after it was signed, or another CA signed it{}",
                    document.string(), ca_path.string(), openssl_error()));
  }
}

}  // namespace

void check_security_files(const SecurityFiles& f) {
  const Certificate identity_ca = read_certificate(f.identity_ca);
  const Certificate permissions_ca = read_certificate(f.permissions_ca);
  const Certificate certificate = read_certificate(f.certificate);
  check_validity(identity_ca.get(), f.identity_ca);
  check_validity(permissions_ca.get(), f.permissions_ca);
  check_validity(certificate.get(), f.certificate);
  if (X509_verify(certificate.get(), X509_get0_pubkey(identity_ca.get())) != 1) {
    ERR_clear_error();
    throw UsageError(
        fmt::format("DDS Security: the certificate {} is not signed by the identity CA {}: it comes from "
                    "another CA (make the run's identities with one barsim security init)",
                    f.certificate.string(), f.identity_ca.string()));
  }
  const Key key(PEM_read_bio_PrivateKey(open_file(f.private_key).get(), nullptr, nullptr, nullptr));
  if (!key || X509_check_private_key(certificate.get(), key.get()) != 1) {
    throw UsageError(fmt::format("DDS Security: {} is not the private key of {}{}", f.private_key.string(),
                                 f.certificate.string(), openssl_error()));
  }
  check_signed(f.governance, f.permissions_ca, permissions_ca.get());
  check_signed(f.permissions, f.permissions_ca, permissions_ca.get());
}

}  // namespace barsim::dds
