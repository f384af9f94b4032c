// The physical parameters of the bar and the two vehicles, validated once: no
// equation (the symbols of the paper's Section III).

#include "core/model/parameters.hpp"

#include <fmt/format.h>
#include <cmath>
#include <stdexcept>

namespace barsim {
namespace {

void require_positive(double value, const std::string& name) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw std::invalid_argument(fmt::format("{} = {} is invalid: expected a finite number > 0", name, value));
  }
}

void require_finite(double value, const std::string& name) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument(fmt::format("{} = {} is invalid: expected a finite number", name, value));
  }
}

}  // namespace

Model::Model(const ModelParameters& parameters) : p_(parameters) {
  require_positive(p_.g, "world.g");
  require_positive(p_.bar.mass, "world.bar.mass");
  require_positive(p_.bar.inertia, "world.bar.inertia");
  for (int i = 0; i < kVehicles; ++i) {
    const VehicleParameters& v = p_.vehicle[i];
    const std::string where = fmt::format("world.vehicle[{}]", i);
    if (v.id != i + 1) {
      throw std::invalid_argument(
          fmt::format("{}.id = {} is invalid: expected vehicle ids 1 and 2, in that order", where, v.id));
    }
    require_positive(v.mass, where + ".mass");
    require_positive(v.cable_length, where + ".cable_length");
    require_finite(v.attachment, where + ".attachment");
  }
  const double d1 = p_.vehicle[0].attachment;
  const double d2 = p_.vehicle[1].attachment;
  // Companion Remark 3: with d1, d2 of the same sign one cable would be in
  // compression at equilibrium, which a cable cannot sustain.
  if (!(d1 * d2 < 0.0)) {
    throw std::invalid_argument(
        fmt::format("world.vehicle attachments d1 = {} and d2 = {} are invalid: expected opposite signs, "
                    "non-zero (companion Remark 3: otherwise one cable is in compression at equilibrium)",
                    d1, d2));
  }
}

int Model::index_of_id(int id) {
  if (id != 1 && id != 2) {
    throw std::invalid_argument(fmt::format("vehicle id {} is invalid: expected 1 or 2", id));
  }
  return id - 1;
}

}  // namespace barsim
