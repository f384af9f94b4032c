// Who flies each vehicle: first come first served, a waiting candidate that
// takes over a lost vehicle, refusals, and an agent that comes back.
#include "runtime/protocol/vehicle_roster.hpp"

#include <gtest/gtest.h>

namespace barsim::dds {
namespace {

using Change = VehicleRoster::Change;
const VehicleRoster::Agent kFirst{11, "11@a"}, kSecond{22, "22@b"}, kThird{33, "33@c"};

std::vector<Change> changes(const std::vector<VehicleRoster::Event>& events) {
  std::vector<Change> out;
  for (const auto& e : events) out.push_back(e.change);
  return out;
}

TEST(VehicleRoster, TheFirstReadyAgentGetsTheVehicleAndAnEpoch) {
  VehicleRoster r;
  const auto events = r.ready(1, kFirst);
  ASSERT_EQ(changes(events), std::vector<Change>{Change::kAssigned});
  EXPECT_EQ(events[0].vehicle, 1);
  EXPECT_EQ(events[0].agent.incarnation, 11u);
  EXPECT_TRUE(r.owns(1, 11));
  EXPECT_FALSE(r.owns(2, 11));
  EXPECT_EQ(r.epoch(1), 1u);
  EXPECT_TRUE(r.ready(1, kFirst).empty()) << "its statuses repeat; nothing changes";
  EXPECT_EQ(r.epoch(1), 1u);
}

TEST(VehicleRoster, ASecondAgentWaitsAndIsRefusedWhenItLeaves) {
  VehicleRoster r;
  r.ready(2, kFirst);
  EXPECT_TRUE(r.ready(2, kSecond).empty()) << "a candidate: no refusal yet (the owner may be dead)";
  EXPECT_TRUE(r.owns(2, 11));
  const auto events = r.left(2, 22, false);
  ASSERT_EQ(changes(events), std::vector<Change>{Change::kRefused});
  EXPECT_EQ(events[0].agent.origin, "22@b");
  ASSERT_TRUE(events[0].owner.has_value());
  EXPECT_EQ(events[0].owner->origin, "11@a");
  EXPECT_TRUE(r.left(2, 22, false).empty()) << "reported once";
}

TEST(VehicleRoster, AWaitingCandidateTakesOverALostVehicleAtOnce) {
  // A service manager restarts a dead agent before its lease lapsed.
  VehicleRoster r;
  r.ready(1, kFirst);
  r.ready(1, kSecond);
  const auto events = r.left(1, 11, false);
  EXPECT_EQ(changes(events), (std::vector<Change>{Change::kLost, Change::kRejoined}));
  EXPECT_EQ(events[0].agent.incarnation, 11u);
  EXPECT_EQ(events[1].agent.incarnation, 22u);
  EXPECT_TRUE(r.owns(1, 22));
  EXPECT_FALSE(r.lost(1));
  EXPECT_EQ(r.epoch(1), 2u);
}

TEST(VehicleRoster, ALostVehicleWaitsForAnAgentAndTheLostOneMayComeBack) {
  VehicleRoster r;
  r.ready(1, kFirst);
  EXPECT_EQ(changes(r.left(1, 11, false)), std::vector<Change>{Change::kLost});
  EXPECT_TRUE(r.lost(1));
  EXPECT_FALSE(r.owner(1).has_value());
  // The same process, frozen past its lease, is alive again: it gets its vehicle back, in a new epoch.
  EXPECT_EQ(changes(r.ready(1, kFirst)), std::vector<Change>{Change::kRejoined});
  EXPECT_TRUE(r.owns(1, 11));
  EXPECT_EQ(r.epoch(1), 2u);
}

TEST(VehicleRoster, AnAgentThatFinishedLeavesItsVehicleAssigned) {
  VehicleRoster r;
  r.ready(2, kFirst);
  EXPECT_TRUE(r.left(2, 11, true).empty());
  EXPECT_TRUE(r.owns(2, 11));
  EXPECT_FALSE(r.lost(2));
}

TEST(VehicleRoster, CandidatesTakeOverInTheOrderTheyCame) {
  VehicleRoster r;
  r.ready(1, kFirst);
  r.ready(1, kThird);
  r.ready(1, kSecond);
  r.left(1, 11, false);
  EXPECT_TRUE(r.owns(1, 33));
  r.left(1, 33, false);
  EXPECT_TRUE(r.owns(1, 22));
  EXPECT_TRUE(r.ready(2, kThird).size() == 1 && r.owns(2, 33)) << "vehicles are independent";
}

}  // namespace
}  // namespace barsim::dds
