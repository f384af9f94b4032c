#include "runtime/topics.hpp"

namespace barsim::dds {

std::string run_partition(const std::string& run_id) { return "barsim.run." + run_id; }

}  // namespace barsim::dds
