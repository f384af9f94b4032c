// barsim security init: the identities, governance and permissions of DDS
// Security for a run (docs/security.md), made with the openssl command: an
// identity CA and a permissions CA, then for every role of
// runtime/transport/security.hpp a key, a certificate the identity CA signs, and a
// permissions document the permissions CA signs (S/MIME), with one
// governance document for the domain.
#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <optional>
#include <sstream>

#include "runtime/process/main_support.hpp"
#include "runtime/transport/security.hpp"
#include "tools/barsim/commands.hpp"

extern char** environ;

namespace barsim::cli {
namespace {

namespace fs = std::filesystem;

/// The openssl program on $PATH.
fs::path openssl_program() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const fs::path candidate = fs::path(dir) / "openssl";
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  throw dds::UsageError("barsim security init needs the openssl command (Debian package openssl)");
}

/// Runs openssl with args, its output into log; throws with the log's text on failure.
void openssl(const std::vector<std::string>& args, const fs::path& log) {
  static const fs::path program = openssl_program();  // looked up once per process
  std::vector<std::string> argv{program.string()};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> raw;
  for (std::string& a : argv) raw.push_back(a.data());
  raw.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int spawned = posix_spawn(&pid, raw[0], &actions, nullptr, raw.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  int status = 0;
  if (spawned == 0) {
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
  }
  if (spawned != 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    throw std::runtime_error(fmt::format("openssl {} failed: {}", args.front(), text.str()));
  }
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error(fmt::format("cannot write {}", path.string()));
}

/// Now plus days, as the documents' validity wants it (UTC, CCYY-MM-DDThh:mm:ss).
std::string utc_time(int days_from_now) {
  const auto t =
      std::chrono::system_clock::to_time_t(std::chrono::system_clock::now() + std::chrono::hours(24) * days_from_now);
  std::tm utc{};
  gmtime_r(&t, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &utc);
  return text;
}

std::string subject_of(std::string_view role) { return fmt::format("/O=barsim/CN={}", role); }

/// The domains element of the governance and the permissions: the one
/// domain, or every domain barsim may use.
std::string domains_xml(std::optional<int> domain) {
  return domain ? fmt::format("<domains><id>{}</id></domains>", *domain)
                : std::string("<domains><id_range><min>0</min><max>230</max></id_range></domains>");
}

/// The DDS Security governance document: the domains, no unauthenticated
/// participant, discovery, liveliness and every topic authenticated and
/// encrypted.
std::string governance_xml(std::optional<int> domain) {
  return fmt::format(R"(<?xml version="1.0" encoding="utf-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="https://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      {}
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)",
                     domains_xml(domain));
}

std::string topics_xml(const char* element, const std::vector<std::string_view>& topics) {
  if (topics.empty()) return "";
  std::string list;
  for (std::string_view t : topics) list += fmt::format("            <topic>{}</topic>\n", t);
  return fmt::format(
      "        <{0}>\n          <topics>\n{1}          </topics>\n          <partitions>\n"
      "            <partition>{2}</partition>\n            <partition>{3}*</partition>\n"
      "          </partitions>\n        </{0}>\n",
      element, list, dds::kLobbyPartition, dds::run_partition(""));
}

/// One role's permissions: what role_topics() lets it publish and subscribe.
std::string permissions_xml(const dds::RoleTopics& r, int days, std::optional<int> domain) {
  return fmt::format(R"(<?xml version="1.0" encoding="utf-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="https://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="barsim_{0}">
      <subject_name>CN={0},O=barsim</subject_name>
      <validity><not_before>{1}</not_before><not_after>{2}</not_after></validity>
      <allow_rule>
        {5}
{3}{4}      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
)",
                     r.role, utc_time(0), utc_time(days), topics_xml("publish", r.publish),
                     topics_xml("subscribe", r.subscribe), domains_xml(domain));
}

void make_ca(const fs::path& dir, const std::string& name, int days, const fs::path& log) {
  const fs::path key = dir / "ca" / (name + "_key.pem");
  openssl({"genrsa", "-out", key.string(), "2048"}, log);
  openssl({"req", "-x509", "-new", "-key", key.string(), "-out", (dir / (name + ".pem")).string(), "-days",
           std::to_string(days), "-subj", fmt::format("/O=barsim/CN=barsim {}", name)},
          log);
}

void sign(const fs::path& dir, const fs::path& xml, const fs::path& p7s, const fs::path& log) {
  openssl({"smime", "-sign", "-in", xml.string(), "-text", "-out", p7s.string(), "-signer",
           (dir / "permissions_ca.pem").string(), "-inkey", (dir / "ca" / "permissions_ca_key.pem").string()},
          log);
}

}  // namespace

void make_security_directory(const fs::path& dir, int days, std::optional<int> domain) {
  fs::create_directories(dir / "ca");
  fs::permissions(dir / "ca", fs::perms::owner_all, fs::perm_options::replace);
  const fs::path log = dir / "ca" / "openssl.log";
  make_ca(dir, "identity_ca", days, log);
  make_ca(dir, "permissions_ca", days, log);
  write_file(dir / "governance.xml", governance_xml(domain));
  sign(dir, dir / "governance.xml", dir / "governance.p7s", log);
  for (const dds::RoleTopics& r : dds::role_topics()) {
    const fs::path own = dir / std::string(r.role);
    fs::create_directories(own);
    const fs::path key = own / "key.pem", request = own / "cert.csr";
    openssl({"genrsa", "-out", key.string(), "2048"}, log);
    openssl({"req", "-new", "-key", key.string(), "-out", request.string(), "-subj", subject_of(r.role)}, log);
    openssl(
        {"x509", "-req", "-in", request.string(), "-CA", (dir / "identity_ca.pem").string(), "-CAkey",
         (dir / "ca" / "identity_ca_key.pem").string(), "-CAcreateserial", "-CAserial",
         (dir / "ca" / "identity_ca.srl").string(), "-days", std::to_string(days), "-out", (own / "cert.pem").string()},
        log);
    fs::remove(request);
    write_file(own / "permissions.xml", permissions_xml(r, days, domain));
    sign(dir, own / "permissions.xml", own / "permissions.p7s", log);
  }
}

int security_init(const SecurityInitOptions& o) {
  if (fs::exists(o.directory / "identity_ca.pem") && !o.force) {
    throw dds::UsageError(fmt::format(
        "{} already holds identities; give --force to replace them (every process of a run must use the same)",
        o.directory.string()));
  }
  make_security_directory(o.directory, o.days, o.domain);
  for (std::string_view role : dds::kSecurityRoles) dds::check_security_files(dds::security_files(o.directory, role));
  if (!o.quiet) {
    fmt::print("barsim security init: identities for {} in {} (valid {} days, {}; the CAs' keys are in {})\n",
               fmt::join(dds::kSecurityRoles, ", "), o.directory.string(), o.days,
               o.domain ? fmt::format("domain {} only", *o.domain) : std::string("domains 0 to 230"),
               (o.directory / "ca").string());
  }
  return kExitOk;
}

}  // namespace barsim::cli
