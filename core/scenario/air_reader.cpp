// Reads the vehicles' actuator and drag keys and the [wind] table of a
// scenario file: no equation.

#include "core/scenario/air_reader.hpp"

#include <fmt/format.h>

#include <limits>

namespace barsim {

VehicleAirframe read_vehicle_airframe(TomlTable& vehicle) {
  VehicleAirframe a;
  a.actuator.max_thrust =
      vehicle.number("max_thrust", std::numeric_limits<double>::infinity(), NumberRange::positive());
  a.actuator.time_constant = vehicle.number("motor_time_constant", 0.0, NumberRange::non_negative());
  a.drag.coefficient = vehicle.number("drag", 0.0, NumberRange::non_negative());
  if (vehicle.text("drag_model", "linear", {"linear", "quadratic"}) == "quadratic") {
    a.drag.model = DragModel::kQuadratic;
  }
  return a;
}

WindSettings read_wind(TomlTable& top, double control_period) {
  WindSettings w;
  std::optional<TomlTable> t = top.table("wind");
  if (!t) return w;
  w.mean = t->vector3("velocity", w.mean);
  w.gust_intensity = t->number("gust_intensity", w.gust_intensity, NumberRange::non_negative());
  w.gust_length = t->number("gust_length", w.gust_length, NumberRange::positive());
  t->reject_unknown_keys();
  if (!w.gusty()) return w;
  const double V = w.mean.norm();
  if (!(V > 0.0)) {
    t->fail_value("gust_intensity",
                  "0 in still air (wind.velocity = [0, 0, 0]): the Dryden filters' time scale "
                  "gust_length / V needs a mean wind speed V > 0");
  }
  if (!(Vector3(w.mean.x(), w.mean.y(), 0.0).norm() > 1e-9)) {
    t->fail_value("velocity", fmt::format("a mean wind with a horizontal part with wind.gust_intensity > 0 (line {}): "
                                          "the along-wind gust is horizontal, along it",
                                          t->line_of("gust_intensity")));
  }
  const double shortest = V * control_period / kMaxStepsPerGustTime;
  if (w.gust_length < shortest) {
    t->fail_value("gust_length",
                  fmt::format("at least |velocity| control_period / {} = {:.6g} m: gusts that decorrelate within a "
                              "hundredth of a step are white noise held over it",
                              kMaxStepsPerGustTime, shortest));
  }
  return w;
}

}  // namespace barsim
