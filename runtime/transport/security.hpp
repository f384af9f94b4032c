// DDS Security (docs/security.md): the identities `barsim security init`
// makes, one per role, where each role's files are, what each role may
// publish and subscribe, and the checks barsim makes of them before a
// participant opens (so that an expired certificate, one from another CA or
// a document changed after signing is refused with a message that says
// which file and why, not only by the middleware's handshake).
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/protocol/messages.hpp"

namespace barsim::dds {

/// The roles that hold an identity: one per process of a run ("monitor" is
/// barsim run's own participant); a bridge for vehicle N takes agentN's.
inline constexpr std::array<std::string_view, 6> kSecurityRoles{"plant",      "agent1",   "agent2",
                                                                "supervisor", "recorder", "monitor"};

/// The role of a process: "plant", "agent1", ... (kLauncher is "monitor").
std::string security_role(Role role, int id);

/// Where one role's files are in a directory barsim security init made.
struct SecurityFiles {
  std::filesystem::path identity_ca;     ///< DIR/identity_ca.pem: signs the identities
  std::filesystem::path permissions_ca;  ///< DIR/permissions_ca.pem: signs governance and permissions
  std::filesystem::path governance;      ///< DIR/governance.p7s (S/MIME of governance.xml)
  std::filesystem::path certificate;     ///< DIR/ROLE/cert.pem
  std::filesystem::path private_key;     ///< DIR/ROLE/key.pem
  std::filesystem::path permissions;     ///< DIR/ROLE/permissions.p7s (S/MIME of permissions.xml)
};

/// The files of `role` in `dir`. Throws UsageError naming the first one
/// missing, or an unknown role.
SecurityFiles security_files(const std::filesystem::path& dir, std::string_view role);

/// What a role may publish and subscribe: topic names of runtime/protocol/topics.hpp.
struct RoleTopics {
  std::string_view role;
  std::vector<std::string_view> publish;
  std::vector<std::string_view> subscribe;
};

/// Every role's topics, in the order of kSecurityRoles. Agent N publishes
/// vehicle N's command topic only (command_topic(N)): DDS permissions name
/// topics, not the keys of one, so each vehicle's commands have their own.
const std::vector<RoleTopics>& role_topics();

/// Checks what the middleware would check later, with messages that name
/// the file: the identity certificate is within its validity and signed by
/// the identity CA, its key is the certificate's, and the governance and
/// permissions documents are signed by the permissions CA and unchanged
/// since. Throws UsageError with the first problem.
void check_security_files(const SecurityFiles& files);

}  // namespace barsim::dds
