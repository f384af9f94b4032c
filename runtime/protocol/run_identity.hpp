// A run's identity. The supervisor (or `barsim run`) makes a random run id;
// every process binds itself to one run and meets the others in that run's
// DDS partition only, so samples of another run on the same domain never
// reach it (docs/runtime.md, "Runs and their identity").
#pragma once

#include <string>

namespace barsim::dds {

/// A fresh random run id: 12 lowercase hexadecimal digits.
std::string new_run_id();

/// "" if id is a valid run id (1-64 characters of [A-Za-z0-9_-]), else why not.
std::string run_id_problem(const std::string& id);

}  // namespace barsim::dds
