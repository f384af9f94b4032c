#include "runtime/convert.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <random>

#include "core/model/equilibrium.hpp"
#include "tests/unit/support/test_models.hpp"

namespace barsim::dds {
namespace {

double random_double(std::mt19937_64& rng) {
  // Any bit pattern that is a finite double, including subnormals.
  for (;;) {
    const std::uint64_t bits = rng();
    double d;
    std::memcpy(&d, &bits, sizeof d);
    if (std::isfinite(d)) return d;
  }
}

Vector3 random_vector(std::mt19937_64& rng) { return {random_double(rng), random_double(rng), random_double(rng)}; }

TEST(Convert, StateRoundTripsBitForBit) {
  std::mt19937_64 rng(201);
  PlantSample s;
  s.step = 123456789;
  s.t = random_double(rng);
  for (Eigen::Index k = 0; k < 24; ++k) s.x.x(k) = random_double(rng);
  s.tension = {random_double(rng), random_double(rng)};
  s.residual = random_double(rng);
  for (HeldCommand& h : s.held) {
    h.step = static_cast<std::int64_t>(rng() >> 2);
    h.age = random_double(rng);
    h.command.u = random_vector(rng);
    h.command.thrust = random_vector(rng);
    h.command.r = random_vector(rng);
    h.command.xi = random_double(rng);
    h.command.saturated = static_cast<unsigned>(rng());
  }
  s.flags = barsim_msg_STATE_FINAL;
  const PlantSample back = from_msg(to_msg(s));
  EXPECT_EQ(std::memcmp(back.x.x.data(), s.x.x.data(), sizeof(double) * 24), 0);
  EXPECT_EQ(back.step, s.step);
  EXPECT_EQ(back.t, s.t);
  EXPECT_EQ(back.tension, s.tension);
  EXPECT_EQ(back.flags, s.flags);
  for (size_t j = 0; j < kVehicles; ++j) {
    EXPECT_EQ(back.held[j].step, s.held[j].step);
    EXPECT_EQ(back.held[j].command.thrust, s.held[j].command.thrust);
    EXPECT_EQ(back.held[j].command.xi, s.held[j].command.xi);
    EXPECT_EQ(back.held[j].command.saturated, s.held[j].command.saturated);
  }
}

TEST(Convert, RecordPairsAStateWithTheCommandsHeldOverIt) {
  PlantSample state, next;
  state.step = 7;
  state.t = 0.07;
  state.tension = {10.0, 11.0};
  next.held[0].command.u = Vector3(1, 2, 3);
  next.held[1].command.xi = -4.5;
  const StepRecord r = step_record(state, next);
  EXPECT_EQ(r.step, 7);
  EXPECT_EQ(r.t, 0.07);
  EXPECT_EQ(r.command[0].u, Vector3(1, 2, 3));
  EXPECT_EQ(r.command[1].xi, -4.5);
  EXPECT_EQ(r.tension[1], 11.0);
}

TEST(Convert, EventsRoundTrip) {
  const SetpointEvent sp{3, 55.0, PoseSetpoint{Vector3(0.9, -0.5, 0.4), 1.5707963267948966, 0.1}, "rotate"};
  const SetpointEvent sp_back = from_msg(to_msg(sp));
  EXPECT_EQ(sp_back.sequence, 3u);
  EXPECT_EQ(sp_back.time, 55.0);
  EXPECT_EQ(sp_back.setpoint.p_W, sp.setpoint.p_W);
  EXPECT_EQ(sp_back.setpoint.yaw, sp.setpoint.yaw);
  const DisturbanceEvent d{2, 100.0, 0.2, DisturbanceTarget::kVehicle2, Vector3(0, 15, 0), 0.0, "kick"};
  const DisturbanceEvent d_back = from_msg(to_msg(d));
  EXPECT_EQ(d_back.target, DisturbanceTarget::kVehicle2);
  EXPECT_EQ(d_back.force, d.force);
  EXPECT_EQ(d_back.duration, 0.2);
}

TEST(Convert, CommandCarriesItsVehicleStepAndIncarnation) {
  CommandSample c{2, 41, 99, {}};
  c.command.thrust = Vector3(0.5, 0.25, 30.0);
  const CommandSample back = from_msg(to_msg(c));
  EXPECT_EQ(back.vehicle_id, 2);
  EXPECT_EQ(back.step, 41);
  EXPECT_EQ(back.incarnation, 99u);
  EXPECT_EQ(back.command.thrust, c.command.thrust);
}

TEST(Convert, AVehicleDescriptionSaysItsHoverThrustAndWhichLawFliesIt) {
  const Model model = test::experiment_model();
  const auto controllers = test::designed_controllers(model, test::paper_base_gains());
  const std::string origin = "1@host";
  barsim_msg_VehicleDescription m = vehicle_description(model, 1, controllers[1], origin);
  EXPECT_EQ(m.vehicle_id, 2);
  EXPECT_EQ(from_msg(m.hover_thrust), equilibrium_input(model, 1));  // companion eq. 24
  EXPECT_EQ(law_of(m, controllers[1]), VehicleLaw::kBarsim);
  EXPECT_EQ(law_of(m, controllers[0]), VehicleLaw::kOwn);  // vehicle 1's gains differ
  m.ki_z = std::numeric_limits<double>::quiet_NaN();       // a bridge with no integrator
  EXPECT_EQ(law_of(m, controllers[1]), VehicleLaw::kOwn);
}

}  // namespace
}  // namespace barsim::dds
