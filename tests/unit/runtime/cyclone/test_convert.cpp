// Cyclone's wire types as the converters fill them: each value in the IDL
// field of its name, the IDL's constants for barsim's enumerators, null
// strings read as empty, batches in the codec's scratch. That every message
// comes back bit for bit is tests/unit/runtime/test_field_tables.cpp's.
#include "runtime/transport/cyclone/convert.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "runtime/transport/cyclone/wire.hpp"
#include "tests/unit/support/random_bits.hpp"

namespace barsim::dds::cyclone {
namespace {

using barsim::test::random_double;
using barsim::test::random_vector;

bool same(const barsim_msg_Vec3& m, const Vector3& v) { return m.x == v(0) && m.y == v(1) && m.z == v(2); }

TEST(Convert, EachPartOfTheStateGoesToTheFieldOfItsName) {
  std::mt19937_64 rng(201);
  PlantSample s;
  for (Eigen::Index k = 0; k < s.x.x.size(); ++k) s.x.x(k) = random_double(rng);
  s.tension = {random_double(rng), random_double(rng)};
  s.held[1].command.r_next = random_vector(rng);
  s.held[1].command.xi_next = random_double(rng);
  Scratch scratch;
  const barsim_msg_SystemState m = to_msg(s, scratch);
  EXPECT_TRUE(same(m.p, s.x.p()) && same(m.n, s.x.n()) && same(m.v, s.x.v()) && same(m.w, s.x.w()));
  for (int i = 0; i < kVehicles; ++i) {
    EXPECT_TRUE(same(m.p_vehicle[i], s.x.p_vehicle(i)) && same(m.v_vehicle[i], s.x.v_vehicle(i))) << i;
    EXPECT_EQ(m.tension[i], s.tension[static_cast<std::size_t>(i)]);
  }
  EXPECT_TRUE(same(m.held[1].command.r_next, s.held[1].command.r_next));
  EXPECT_EQ(m.held[1].command.xi_next, s.held[1].command.xi_next);
}

TEST(Convert, TheCablesGoToTheFieldsOfTheirNames) {
  PlantSample s;
  s.cables.taut = {false, true};
  s.cables.impulse = {0.25, 0.5};
  s.cables.events[1] = CableEvent{1.25, 1, CableEventKind::kSnap, 0.5, 0.125, true};
  s.cables.event_count = 2;
  Scratch scratch;
  const barsim_msg_SystemState m = to_msg(s, scratch);
  EXPECT_FALSE(m.taut[0]);
  EXPECT_TRUE(m.taut[1]);
  EXPECT_EQ(m.impulse[1], 0.5);
  EXPECT_EQ(m.cable_event_count, 2);
  const barsim_msg_CableEvent& e = m.cable_events[1];
  EXPECT_EQ(e.t, 1.25);
  EXPECT_EQ(e.cable, 1);
  EXPECT_EQ(e.kind, barsim_msg_CABLE_SNAP);
  EXPECT_EQ(e.impulse, 0.5);
  EXPECT_EQ(e.energy_lost, 0.125);
  EXPECT_TRUE(e.taut_after);
}

TEST(Convert, EventsAndEnumeratorsTravelAsTheIdlNamesThem) {
  Scratch scratch;
  const SetpointEvent sp{3, 55.0, PoseSetpoint{Vector3(0.9, -0.5, 0.4), 1.5707963267948966, 0.1, -2.5}, "rotate"};
  const barsim_msg_Setpoint m = to_msg(sp, scratch);
  EXPECT_EQ(m.sequence_number, 3u);
  EXPECT_EQ(m.effective_time, 55.0);
  EXPECT_TRUE(same(m.position, sp.setpoint.p_W));
  EXPECT_EQ(m.normal_force, -2.5);
  EXPECT_STREQ(m.label, "rotate");
  DisturbanceEvent d;
  d.target = DisturbanceTarget::kVehicle2;
  EXPECT_EQ(to_msg(d, scratch).target, barsim_msg_TARGET_VEHICLE2);
  RunAnnouncement run;
  run.clock = ClockMode::kRealtime;
  EXPECT_EQ(to_msg(run, scratch).clock, barsim_msg_RUN_CLOCK_REALTIME);
  EXPECT_EQ(to_msg(Incident{}, scratch).kind, barsim_msg_INCIDENT_FAULT);
  EXPECT_EQ(to_msg(StatusMessage{Role::kRecorder, 0, 1, Phase::kPaused, 0, "", ""}, scratch).phase,
            barsim_msg_PHASE_PAUSED);
}

TEST(Convert, AClockOffTheListIsLockstep) {
  barsim_msg_RunInfo m{};
  m.clock = 7;
  RunAnnouncement run;
  run.clock = ClockMode::kRealtime;
  from_msg(m, run);
  EXPECT_EQ(run.clock, ClockMode::kLockstep);
}

TEST(Convert, AnInstanceChangeWithoutStringsDecodesAsEmpty) {
  barsim_msg_Status m{};  // an instance change: only the key fields are set, the strings are null
  m.role = barsim_msg_ROLE_PLANT;
  StatusMessage s{Role::kAgent, 2, 3, Phase::kDone, 4, "was", "here"};
  from_msg(m, s);
  EXPECT_EQ(s.role, Role::kPlant);
  EXPECT_EQ(s.origin, "");
  EXPECT_EQ(s.message, "");
  RunAnnouncement run;
  run.run_id = "old";
  from_msg(barsim_msg_RunInfo{}, run);
  EXPECT_EQ(run.run_id, "");
}

TEST(Convert, AVehicleDescriptionKeepsEveryGainAndSaturationInOrder) {
  std::mt19937_64 rng(202);
  VehicleDescription d;
  d.vehicle_id = 1;
  d.gains.kp_psi = random_double(rng);
  d.gains.ki_z = std::numeric_limits<double>::quiet_NaN();  // a bridge with no integrator
  for (double& s : d.saturation) s = random_double(rng);
  Scratch scratch;
  const barsim_msg_VehicleDescription m = to_msg(d, scratch);
  EXPECT_EQ(m.kp_psi, d.gains.kp_psi);
  EXPECT_TRUE(std::isnan(m.ki_z));
  for (std::size_t ch = 0; ch < d.saturation.size(); ++ch) EXPECT_EQ(m.saturation[ch], d.saturation[ch]);
}

TEST(Codec, ABatchTravelsInOrderInTheCodecsScratchAndRefusesMoreThanTheWireHolds) {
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
  EXPECT_EQ(m.states._maximum, barsim_msg_TRAJECTORY_BATCH);
  EXPECT_EQ(m.states._buffer, codec.scratch.states.data());
  EXPECT_FALSE(m.states._release);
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
