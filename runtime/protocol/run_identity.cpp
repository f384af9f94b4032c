#include "runtime/protocol/run_identity.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <random>

namespace barsim::dds {
namespace {

constexpr std::size_t kMaxRunIdLength = 64;

}  // namespace

std::string new_run_id() {
  std::random_device entropy;
  std::uniform_int_distribution<std::uint64_t> digits(0, (std::uint64_t{1} << 48) - 1);
  return fmt::format("{:012x}", digits(entropy));
}

std::string run_id_problem(const std::string& id) {
  const bool allowed =
      std::all_of(id.begin(), id.end(), [](unsigned char c) { return std::isalnum(c) != 0 || c == '-' || c == '_'; });
  if (id.empty() || id.size() > kMaxRunIdLength || !allowed) {
    return fmt::format("run id \"{}\" is invalid: expected 1 to {} characters of A-Z, a-z, 0-9, - and _", id,
                       kMaxRunIdLength);
  }
  return "";
}

}  // namespace barsim::dds
