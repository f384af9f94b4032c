#include "runtime/protocol/vehicle_description.hpp"

#include "core/model/equilibrium.hpp"

namespace barsim::dds {

VehicleDescription vehicle_description(const Model& model, int index, const ControllerParameters& c,
                                       const std::string& origin) {
  VehicleDescription d;
  d.vehicle_id = index + 1;
  d.mass = model.m_vehicle(index);
  d.cable_length = model.l(index);
  d.attachment = model.d(index);
  d.gains = c.gains;
  d.bar_mass_estimate = c.bar_mass_estimate;
  d.mass_estimate = c.vehicle_mass_estimate;
  for (size_t ch = 0; ch < kSaturationChannels.size(); ++ch)
    d.saturation[ch] = c.saturation.*kSaturationChannels[ch].member;
  d.hover_thrust = equilibrium_input(model, index);  // companion eq. 24
  d.origin = origin;
  return d;
}

VehicleLaw law_of(const VehicleDescription& d, const ControllerParameters& scenario) {
  bool same = d.bar_mass_estimate == scenario.bar_mass_estimate && d.mass_estimate == scenario.vehicle_mass_estimate;
#define BARSIM_SAME_GAIN(name, unit, positive) same = same && d.gains.name == scenario.gains.name;
  BARSIM_VEHICLE_GAINS(BARSIM_SAME_GAIN)
#undef BARSIM_SAME_GAIN
  return same ? VehicleLaw::kBarsim : VehicleLaw::kOwn;
}

}  // namespace barsim::dds
