#include "runtime/middleware.hpp"

#include "runtime/middlewares.hpp"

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
  switch (config.middleware) {
    case Middleware::kCyclone:
      return cyclone::open_participant(config);
    case Middleware::kFastdds:
      return fastdds::open_participant(config);
  }
  throw std::logic_error("unknown middleware");
}

}  // namespace barsim::dds
