// What the tests of the middleware interface share: each middleware's
// loopback configuration, and polling a reader with a bound.
#pragma once

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "runtime/protocol/watchdog.hpp"
#include "runtime/transport/middleware.hpp"

namespace barsim::dds::test {

/// The text of the project's loopback configuration of a middleware.
inline std::string loopback_config_text(Middleware middleware) {
  std::ifstream in(middleware == Middleware::kFastdds ? BARSIM_FASTDDS_LOOPBACK_CONFIG : BARSIM_LOOPBACK_CONFIG);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Takes from reader until done() or 10 s passed.
template <typename Done>
void take_until(Reader& reader, Done done) {
  Watchdog watchdog(10.0);
  while (!done() && !watchdog.expired()) {
    reader.take();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

}  // namespace barsim::dds::test
