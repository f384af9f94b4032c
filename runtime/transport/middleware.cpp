#include "runtime/transport/middleware.hpp"

#include "runtime/protocol/exit_status.hpp"

#include "runtime/transport/middlewares.hpp"

namespace barsim::dds {

const char* middleware_name(Middleware middleware) {
  return middleware == Middleware::kFastdds ? "fastdds" : "cyclone";
}

std::optional<Middleware> middleware_named(std::string_view name) {
  for (const Middleware m : kMiddlewares) {
    if (name == middleware_name(m)) return m;
  }
  return std::nullopt;
}

std::unique_ptr<Participant> open_participant(const ParticipantConfig& config) {
  if (config.security) check_security_files(*config.security);
  switch (config.middleware) {
    case Middleware::kCyclone:
      return cyclone::open_participant(config);
    case Middleware::kFastdds:
      if (config.security) {
        throw UsageError("--security: DDS Security runs on Cyclone DDS only (docs/security.md); give --dds cyclone");
      }
      return fastdds::open_participant(config);
  }
  throw std::logic_error("unknown middleware");
}

std::string host_config(Middleware middleware, const HostConfig& host) {
  return middleware == Middleware::kFastdds ? fastdds::host_config(host) : cyclone::host_config(host);
}

}  // namespace barsim::dds
