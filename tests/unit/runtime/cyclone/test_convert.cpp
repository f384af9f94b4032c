// Every message type to its Cyclone wire type and back, bit for bit.
#include "runtime/cyclone/convert.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <random>

#include "runtime/cyclone/wire.hpp"
#include "tests/unit/support/random_bits.hpp"

namespace barsim::dds::cyclone {
namespace {

using barsim::test::random_double;
using barsim::test::random_vector;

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
  s.flags = kStateFinal;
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

TEST(Convert, EventsRoundTrip) {
  const SetpointEvent sp{3, 55.0, PoseSetpoint{Vector3(0.9, -0.5, 0.4), 1.5707963267948966, 0.1, -2.5}, "rotate"};
  const SetpointEvent sp_back = from_msg(to_msg(sp));
  EXPECT_EQ(sp_back.sequence, 3u);
  EXPECT_EQ(sp_back.time, 55.0);
  EXPECT_EQ(sp_back.setpoint.p_W, sp.setpoint.p_W);
  EXPECT_EQ(sp_back.setpoint.yaw, sp.setpoint.yaw);
  EXPECT_EQ(sp_back.setpoint.pitch, sp.setpoint.pitch);
  EXPECT_EQ(sp_back.setpoint.normal_force, -2.5);
  EXPECT_EQ(sp_back.label, "rotate");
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

TEST(Convert, StatusAndRunAnnouncementRoundTrip) {
  const StatusMessage st{Role::kAgent, 2, 77, Phase::kPaused, 123, "9@host", "waiting"};
  const StatusMessage st_back = from_msg(to_msg(st));
  EXPECT_EQ(st_back.role, Role::kAgent);
  EXPECT_EQ(st_back.id, 2);
  EXPECT_EQ(st_back.incarnation, 77u);
  EXPECT_EQ(st_back.phase, Phase::kPaused);
  EXPECT_EQ(st_back.step, 123);
  EXPECT_EQ(st_back.origin, "9@host");
  EXPECT_EQ(st_back.message, "waiting");
  const RunAnnouncement run{
      "abc", 41,  1766592000123456789, "0123456789abcdef", "1@h", "paper", ClockMode::kRealtime, 0.01, 13000, 4,
      2,     true};
  const RunAnnouncement run_back = from_msg(to_msg(run));
  EXPECT_EQ(run_back.run_id, "abc");
  EXPECT_EQ(run_back.incarnation, 41u);
  EXPECT_EQ(run_back.announced_ns, 1766592000123456789);
  EXPECT_EQ(run_back.scenario_digest, "0123456789abcdef");
  EXPECT_EQ(run_back.clock, ClockMode::kRealtime);
  EXPECT_EQ(to_msg(run).clock, barsim_msg_RUN_CLOCK_REALTIME);
  EXPECT_EQ(run_back.last_step, 13000);
  EXPECT_EQ(run_back.disturbances_total, 2u);
  EXPECT_TRUE(run_back.recorder);
}

TEST(Convert, AnInstanceChangeWithoutStringsDecodesAsEmpty) {
  barsim_msg_Status m{};  // an instance change: only the key fields are set, the strings are null
  m.role = barsim_msg_ROLE_PLANT;
  const StatusMessage s = from_msg(m);
  EXPECT_EQ(s.role, Role::kPlant);
  EXPECT_EQ(s.origin, "");
  EXPECT_EQ(s.message, "");
  EXPECT_EQ(from_msg(barsim_msg_RunInfo{}).run_id, "");
}

TEST(Convert, ProtocolMessagesRoundTrip) {
  const Assignment a = from_msg(to_msg(Assignment{2, 41, "5@h", 3}));
  EXPECT_EQ(a.vehicle_id, 2);
  EXPECT_EQ(a.incarnation, 41u);
  EXPECT_EQ(a.origin, "5@h");
  EXPECT_EQ(a.epoch, 3u);
  const Incident i = from_msg(to_msg(Incident{10, 0.1, IncidentKind::kRowsLost, 0, 0.0, "gone", 20}));
  EXPECT_EQ(i.kind, IncidentKind::kRowsLost);
  EXPECT_EQ(to_msg(Incident{}).kind, barsim_msg_INCIDENT_FAULT);
  EXPECT_EQ(i.message, "gone");
  EXPECT_EQ(i.last_step, 20);
  const EventReport r = from_msg(to_msg(EventReport{Role::kPlant, 0, "1@h", ReportKind::kCommand, 0, false, 7, "why"}));
  EXPECT_EQ(r.kind, ReportKind::kCommand);
  EXPECT_FALSE(r.applied);
  EXPECT_EQ(r.reason, "why");
  EXPECT_EQ(from_msg(to_msg(Recorded{9, 1234})).rows, 1234);
  EXPECT_EQ(from_msg(to_msg(Progress{50, 0.5})).step, 50);
}

TEST(Convert, AVehicleDescriptionKeepsEveryGainAndSaturationInOrder) {
  std::mt19937_64 rng(202);
  VehicleDescription d;
  d.vehicle_id = 1;
  d.mass = random_double(rng);
  d.gains.kp_psi = random_double(rng);
  d.gains.ki_z = std::numeric_limits<double>::quiet_NaN();  // a bridge with no integrator
  for (double& s : d.saturation) s = random_double(rng);
  d.hover_thrust = random_vector(rng);
  d.origin = "3@h";
  const barsim_msg_VehicleDescription m = to_msg(d);
  EXPECT_EQ(m.kp_psi, d.gains.kp_psi);
  for (std::size_t ch = 0; ch < d.saturation.size(); ++ch) EXPECT_EQ(m.saturation[ch], d.saturation[ch]);
  const VehicleDescription back = from_msg(m);
  EXPECT_EQ(back.mass, d.mass);
  EXPECT_TRUE(std::isnan(back.gains.ki_z));
  EXPECT_EQ(back.saturation, d.saturation);
  EXPECT_EQ(back.hover_thrust, d.hover_thrust);
  EXPECT_EQ(back.origin, "3@h");
}

TEST(Codec, ABatchTravelsInOrderAndRefusesMoreThanTheWireHolds) {
  StateBatch batch;
  for (std::int64_t k = 0; k < 5; ++k) {
    PlantSample s;
    s.step = 100 + k;
    s.flags = k == 4 ? kStateEpilogue : 0u;
    batch.states.push_back(s);
  }
  Codec<StateBatch> codec;
  const barsim_msg_StateBatch m = codec.encode(batch);
  ASSERT_EQ(m.states._length, 5u);
  EXPECT_EQ(m.states._buffer[3].step, 103);
  StateBatch back;
  codec.decode(m, back);
  ASSERT_EQ(back.states.size(), 5u);
  EXPECT_EQ(back.states[4].step, 104);
  EXPECT_EQ(back.states[4].flags, kStateEpilogue);
  batch.states.resize(StateBatch::kCapacity + 1);
  EXPECT_THROW(codec.encode(batch), std::logic_error);
}

}  // namespace
}  // namespace barsim::dds::cyclone
