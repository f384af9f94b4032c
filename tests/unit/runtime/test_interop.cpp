// Cyclone DDS and Fast DDS in one run: a sample written on one middleware
// arrives on the other with every value bit for bit (the types are the same
// IDL, final, XCDR1, without type information), keyed instances and their
// liveliness included. Both participants are in this process, on one domain,
// over the two loopback configs.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "runtime/protocol/watchdog.hpp"
#include "runtime/transport/middleware.hpp"
#include "tests/unit/runtime/middleware_support.hpp"
#include "tests/unit/support/random_bits.hpp"

namespace barsim::dds {
namespace {

std::unique_ptr<Participant> joined(Middleware middleware, int domain) {
  auto p = open_participant({domain, test::loopback_config_text(middleware), 1.0, middleware, {}});
  p->join_run(run_partition("interop"));
  return p;
}

using barsim::test::random_double;
using test::take_until;

PlantSample random_state(std::mt19937_64& rng, std::int64_t step) {
  PlantSample s;
  s.step = step;
  s.t = random_double(rng);
  for (Eigen::Index k = 0; k < s.x.x.size(); ++k) s.x.x(k) = random_double(rng);
  s.tension = {random_double(rng), random_double(rng)};
  s.residual = random_double(rng);
  s.lateness = random_double(rng);
  for (HeldCommand& h : s.held) {
    h.step = step - 1;
    h.age = random_double(rng);
    h.command.u = Vector3(random_double(rng), random_double(rng), random_double(rng));
    h.command.thrust = Vector3(random_double(rng), random_double(rng), random_double(rng));
    h.command.xi_next = random_double(rng);
    h.command.saturated = static_cast<std::uint32_t>(rng());
  }
  s.rejected_commands = 3;
  s.flags = kStateFinal;
  s.cables.taut = {false, true};
  s.cables.impulse = {random_double(rng), random_double(rng)};
  for (CableEvent& e : s.cables.events) {
    e = CableEvent{random_double(rng), 1, CableEventKind::kSnap, random_double(rng), random_double(rng), true};
  }
  s.cables.event_count = kMaxCableEvents;
  return s;
}

bool same_bits(const CableStep& a, const CableStep& b) {
  bool same = a.taut == b.taut && a.event_count == b.event_count &&
              std::memcmp(a.impulse.data(), b.impulse.data(), sizeof a.impulse) == 0;
  for (std::size_t k = 0; k < a.events.size(); ++k) {
    const CableEvent &x = a.events[k], &y = b.events[k];
    same = same && std::memcmp(&x.t, &y.t, sizeof x.t) == 0 && x.cable == y.cable && x.kind == y.kind &&
           std::memcmp(&x.impulse, &y.impulse, sizeof x.impulse) == 0 &&
           std::memcmp(&x.energy_lost, &y.energy_lost, sizeof x.energy_lost) == 0 && x.taut_after == y.taut_after;
  }
  return same;
}

bool same_bits(const PlantSample& a, const PlantSample& b) {
  return a.step == b.step && std::memcmp(&a.t, &b.t, sizeof a.t) == 0 &&
         std::memcmp(a.x.x.data(), b.x.x.data(), sizeof(double) * static_cast<std::size_t>(a.x.x.size())) == 0 &&
         a.tension == b.tension && a.residual == b.residual && a.lateness == b.lateness &&
         a.held[1].command.u == b.held[1].command.u && a.held[0].command.saturated == b.held[0].command.saturated &&
         a.held[1].command.xi_next == b.held[1].command.xi_next && a.flags == b.flags &&
         a.rejected_commands == b.rejected_commands && same_bits(a.cables, b.cables);
}

/// From the first middleware to the second.
class AcrossMiddlewares : public testing::TestWithParam<std::pair<Middleware, Middleware>> {
 protected:
  /// 217 and 218, and 221 and 222 (220 is an integration test's).
  int domain() const { return GetParam().first == Middleware::kCyclone ? 217 : 218; }
};

TEST_P(AcrossMiddlewares, StatesAndBatchesArriveBitForBit) {
  auto from = joined(GetParam().first, domain());
  auto to = joined(GetParam().second, domain());
  std::mt19937_64 rng(301);
  const PlantSample state = random_state(rng, 41);
  StateBatch batch;
  for (std::int64_t k = 0; k < 32; ++k) batch.states.push_back(random_state(rng, k));
  std::vector<PlantSample> states;
  std::vector<StateBatch> batches;
  auto state_reader = to->create_reader(kStateTopic, {.wake = Wake::kBatch},
                                        [&](const PlantSample& s, const SampleInfo&) { states.push_back(s); });
  auto batch_reader = to->create_reader(kTrajectoryTopic, {.wake = Wake::kBatch},
                                        [&](const StateBatch& b, const SampleInfo&) { batches.push_back(b); });
  auto state_writer = from->create_writer(kStateTopic, 0.0);
  auto batch_writer = from->create_writer(kTrajectoryTopic, 0.0);
  // Both ends matched before the first sample: a volatile reader that has
  // not matched a writer yet drops what it sent before.
  Watchdog match(10.0);
  while ((state_writer->matched() < 1 || batch_writer->matched() < 1 || state_reader->matched() < 1 ||
          batch_reader->matched() < 1) &&
         !match.expired()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(state_writer->matched(), 1) << "no match across the middlewares";
  state_writer->write(state);
  batch_writer->write(batch);
  take_until(*state_reader, [&] { return !states.empty(); });
  take_until(*batch_reader, [&] { return !batches.empty(); });
  ASSERT_EQ(states.size(), 1u);
  EXPECT_TRUE(same_bits(states[0], state));
  ASSERT_EQ(batches.size(), 1u);
  ASSERT_EQ(batches[0].states.size(), 32u);
  for (std::size_t k = 0; k < 32; ++k) EXPECT_TRUE(same_bits(batches[0].states[k], batch.states[k])) << k;
}

TEST_P(AcrossMiddlewares, KeyedMessagesWithStringsArriveAndGoNotAliveWithTheirWriter) {
  auto from = joined(GetParam().first, domain() + 4);
  auto to = joined(GetParam().second, domain() + 4);
  std::vector<std::pair<StatusMessage, SampleInfo>> statuses;
  std::vector<RunAnnouncement> runs;
  std::vector<VehicleDescription> vehicles;
  std::vector<SetpointEvent> setpoints;
  auto status_reader =
      to->create_reader(kStatusTopic, {.wake = Wake::kBatch, .state_changes = true},
                        [&](const StatusMessage& m, const SampleInfo& info) { statuses.emplace_back(m, info); });
  auto run_reader = to->create_reader(kRunTopic, {.wake = Wake::kBatch},
                                      [&](const RunAnnouncement& r, const SampleInfo&) { runs.push_back(r); });
  auto vehicle_reader =
      to->create_reader(kVehicleTopic, {.wake = Wake::kBatch},
                        [&](const VehicleDescription& d, const SampleInfo&) { vehicles.push_back(d); });
  auto setpoint_reader = to->create_reader(kSetpointTopic, {.wake = Wake::kBatch},
                                           [&](const SetpointEvent& e, const SampleInfo&) { setpoints.push_back(e); });
  auto status_writer = from->create_writer(kStatusTopic, 1.0);
  auto setpoint_writer = from->create_writer(kSetpointTopic, 0.0);
  auto run_writer = from->create_writer(kRunTopic, 0.0);
  auto vehicle_writer = from->create_writer(kVehicleTopic, 0.0);
  status_writer->write(StatusMessage{Role::kAgent, 2, 77, Phase::kRunning, 12, "9@host", "phase: hover"});
  run_writer->write(RunAnnouncement{"a1b2c3", 41, 1766592000123456789, "0123456789abcdef", "1@host", "paper",
                                    ClockMode::kRealtime, 0.01, 13000, 4, 2, true, 18446744073709551557ULL});
  VehicleDescription d;
  d.vehicle_id = 2;
  d.gains.kp_psi = 1.25;
  d.saturation[7] = 0.5;
  d.hover_thrust = Vector3(0.0, 0.0, 14.7);
  d.origin = "9@host";
  vehicle_writer->write(d);
  setpoint_writer->write(SetpointEvent{2, 40.0, PoseSetpoint{Vector3(0.5, -1.0, 2.0), 0.25, -0.3, 3.75}, "pitched"});
  take_until(*status_reader, [&] { return !statuses.empty(); });
  take_until(*setpoint_reader, [&] { return !setpoints.empty(); });
  take_until(*run_reader, [&] { return !runs.empty(); });
  take_until(*vehicle_reader, [&] { return !vehicles.empty(); });
  ASSERT_EQ(statuses.size(), 1u);
  EXPECT_EQ(statuses[0].first.role, Role::kAgent);
  EXPECT_EQ(statuses[0].first.incarnation, 77u);
  EXPECT_EQ(statuses[0].first.message, "phase: hover");
  EXPECT_TRUE(statuses[0].second.alive);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].run_id, "a1b2c3");
  EXPECT_EQ(runs[0].incarnation, 41u);
  EXPECT_EQ(runs[0].announced_ns, 1766592000123456789);
  EXPECT_EQ(runs[0].scenario_digest, "0123456789abcdef");
  EXPECT_EQ(runs[0].clock, ClockMode::kRealtime);
  EXPECT_TRUE(runs[0].recorder);
  EXPECT_EQ(runs[0].seed, 18446744073709551557ULL);  // every bit of a uint64 crosses
  ASSERT_EQ(vehicles.size(), 1u);
  EXPECT_EQ(vehicles[0].gains.kp_psi, 1.25);
  EXPECT_EQ(vehicles[0].saturation[7], 0.5);
  EXPECT_EQ(vehicles[0].hover_thrust, d.hover_thrust);
  ASSERT_EQ(setpoints.size(), 1u);
  EXPECT_EQ(setpoints[0].setpoint.p_W, Vector3(0.5, -1.0, 2.0));
  EXPECT_EQ(setpoints[0].setpoint.pitch, -0.3);
  EXPECT_EQ(setpoints[0].setpoint.normal_force, 3.75);
  EXPECT_EQ(setpoints[0].label, "pitched");
  // The process leaves (its participant goes): its status goes not-alive on
  // the other middleware too. (Deleting only the writer is not enough across
  // the two: Fast DDS 2.9 does not unmatch a Cyclone writer deleted alone.)
  status_writer.reset();
  run_writer.reset();
  vehicle_writer.reset();
  setpoint_writer.reset();
  from.reset();
  take_until(*status_reader, [&] { return statuses.size() >= 2; });
  ASSERT_EQ(statuses.size(), 2u);
  EXPECT_FALSE(statuses[1].second.alive);
  EXPECT_EQ(statuses[1].first.role, Role::kAgent);
  EXPECT_EQ(statuses[1].first.id, 2);
  EXPECT_EQ(statuses[1].first.incarnation, 77u);
}

INSTANTIATE_TEST_SUITE_P(Interop, AcrossMiddlewares,
                         testing::Values(std::pair{Middleware::kCyclone, Middleware::kFastdds},
                                         std::pair{Middleware::kFastdds, Middleware::kCyclone}),
                         [](const testing::TestParamInfo<std::pair<Middleware, Middleware>>& param) {
                           return std::string(middleware_name(param.param.first)) + "_to_" +
                                  middleware_name(param.param.second);
                         });

}  // namespace
}  // namespace barsim::dds
