#include "runtime/process/version.hpp"

#include <string_view>

namespace barsim::dds {

std::string version_line(const std::string& program) {
  const std::string_view git = kGitDescription;
  return program + " " + kVersion + (git.empty() ? " (git: unknown)" : " (git " + std::string(git) + ")");
}

}  // namespace barsim::dds
