// What `--version` prints: the project's version and the git description of
// the source tree the program was built from.
#pragma once

#include <string>

namespace barsim::dds {

/// project(VERSION) of CMakeLists.txt: "0.1.0".
extern const char* const kVersion;
/// `git describe --always --dirty --tags` of the source tree when CMake
/// configured the build (runtime/CMakeLists.txt); "" when the sources are
/// not a git checkout of their own (a tarball) or git is missing.
extern const char* const kGitDescription;

/// "barsim 0.1.0 (git v0.1-12-gabcdef1)", or "barsim 0.1.0 (git: unknown)".
std::string version_line(const std::string& program);

}  // namespace barsim::dds
