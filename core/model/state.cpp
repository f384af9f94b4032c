// The names of the 32 states of paper (Pereira, Roque, Dimarogonas, ICRA 2018)
// eq. 1, in its order.

#include "core/model/state.hpp"

namespace barsim {

const std::array<std::string, state_index::kFull>& state_names() {
  static const std::array<std::string, state_index::kFull> names = [] {
    std::array<std::string, state_index::kFull> out;
    const char* groups[] = {"p", "n", "p1", "p2", "v", "w", "v1", "v2", "r1", "r2"};
    const char* axes[] = {"x", "y", "z"};
    int k = 0;
    for (const char* g : groups) {
      for (const char* a : axes) out[k++] = std::string(g) + "_" + a;
    }
    out[k++] = "xi1";
    out[k++] = "xi2";
    return out;
  }();
  return names;
}

}  // namespace barsim
