// A double in the shortest form that reads back to the same value, byte for
// byte as fmt's "{}" writes it (fmt 9: Dragonbox's shortest digits, fixed
// notation for decimal exponents -4 to 15, else d.ddde+XX), without fmt's
// general writer: trajectory.csv's numbers, the bulk of a run's time in a
// campaign. No equation.
#pragma once

#include <fmt/format.h>

namespace barsim {

/// Appends value as fmt::format("{}", value) would.
void append_shortest(fmt::memory_buffer& out, double value);

}  // namespace barsim
