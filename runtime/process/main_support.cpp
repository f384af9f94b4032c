#include "runtime/process/main_support.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <exception>

#include "core/scenario/toml_reader.hpp"
#include "runtime/protocol/lifecycle.hpp"
#include "runtime/protocol/watchdog.hpp"

namespace barsim::dds {

int run_main(const std::string& program, const std::function<void()>& body) {
  return run_main(program, std::function<int()>([&] {
                    body();
                    return kExitOk;
                  }));
}

int run_main(const std::string& program, const std::function<int()>& body) {
  try {
    return body();
  } catch (const ScenarioError& e) {
    fmt::print(stderr, "{}: invalid scenario: {}\n", program, e.what());
    return kExitInvalidInput;
  } catch (const UsageError& e) {
    fmt::print(stderr, "{}: {}\n", program, e.what());
    return kExitInvalidInput;
  } catch (const PlaceTaken& e) {
    fmt::print(stderr, "{}: {}\n", program, e.what());
    return kExitInvalidInput;
  } catch (const Interrupted& e) {
    fmt::print(stderr, "{}: {}\n", program, e.what());
    return kExitInterrupted;
  } catch (const std::exception& e) {
    fmt::print(stderr, "{}: error: {}\n", program, e.what());
    return kExitFailure;
  }
}

}  // namespace barsim::dds
