// The implementations of the middleware interface barsim is built with, one
// folder each; open_participant() (runtime/transport/middleware.hpp) picks one.
#pragma once

#include <memory>

#include "runtime/transport/middleware.hpp"

namespace barsim::dds {

namespace cyclone {
/// Eclipse Cyclone DDS (runtime/transport/cyclone/).
std::unique_ptr<Participant> open_participant(const ParticipantConfig& config);
std::string host_config(const HostConfig& host);
}  // namespace cyclone

namespace fastdds {
/// eProsima Fast DDS (runtime/transport/fastdds/).
std::unique_ptr<Participant> open_participant(const ParticipantConfig& config);
std::string host_config(const HostConfig& host);
}  // namespace fastdds

}  // namespace barsim::dds
