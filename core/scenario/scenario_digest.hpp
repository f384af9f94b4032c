// A scenario's identity: a digest of the values its file gives (the parsed
// TOML, re-serialised with its keys in order), so that comments, layout and
// the order of keys within a table do not change it and any value does.
// The processes of a run compare it (the supervisor announces its own,
// docs/runtime.md): it tells files apart, it is not a cryptographic hash.
#pragma once

#include <string>

#include <toml++/toml.h>

namespace barsim {

/// 16 lowercase hexadecimal digits: FNV-1a (64 bits) of the table's TOML.
std::string scenario_digest(const toml::table& root);

}  // namespace barsim
