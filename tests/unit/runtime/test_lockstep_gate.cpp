// The lockstep gate: state k+1 comes only when both vehicles answered state
// k, the grant covers k+1 with its disturbances in, and the recorder is
// close enough; when it does not, the reason names the first thing missing.
#include "runtime/protocol/lockstep_gate.hpp"

#include <gtest/gtest.h>

namespace barsim::dds {
namespace {

using Answers = LockstepGate::Answers;

TimeGrant grant(std::int64_t horizon, std::uint32_t disturbances = 0) {
  return TimeGrant{horizon, 0.01 * static_cast<double>(horizon), 0, disturbances};
}

TEST(LockstepGate, OpensOnlyWhenAnsweredCoveredAndRecorded) {
  EventLedger disturbances("disturbance", 0);
  LockstepGate gate(disturbances, 100);
  const Answers both{5, 5};
  EXPECT_FALSE(gate.open(5, both)) << "no grant yet";
  gate.set_grant(grant(6));
  EXPECT_TRUE(gate.open(5, both));
  EXPECT_FALSE(gate.open(5, Answers{5, 4}));
  EXPECT_FALSE(gate.open(5, Answers{std::nullopt, 5}));
  EXPECT_FALSE(gate.open(6, Answers{6, 6})) << "the grant covers step 6, not 7";
}

TEST(LockstepGate, ARecorderHoldsTheRunAtHalfItsKeptStates) {
  EventLedger disturbances("disturbance", 0);
  LockstepGate gate(disturbances, 100);
  gate.set_grant(grant(1000));
  gate.set_recording(true);
  gate.set_recorded(0);
  EXPECT_TRUE(gate.recording_allows(99));
  EXPECT_FALSE(gate.recording_allows(100));
  EXPECT_FALSE(gate.open(99, Answers{99, 99}));
  gate.set_recorded(50);
  EXPECT_TRUE(gate.open(99, Answers{99, 99}));
  gate.set_recording(false);
  EXPECT_TRUE(gate.recording_allows(10000)) << "no recorder takes part";
}

TEST(LockstepGate, AGrantWaitsForTheDisturbancesItCounts) {
  EventLedger disturbances("disturbance", 2);
  LockstepGate gate(disturbances, 100);
  gate.set_grant(grant(10, 1));
  EXPECT_FALSE(gate.covered(10));
  EXPECT_EQ(gate.stall_reason(9, Answers{9, 9}, 10.0),
            "disturbance 1 not received within 10 s (granted with 1 issued)");
  disturbances.admit(1);
  EXPECT_TRUE(gate.covered(10));
  disturbances.refused(2, "force 1e+06 N above 1e+05 N");
  gate.set_grant(grant(20, 2));
  EXPECT_EQ(gate.stall_reason(19, Answers{19, 19}, 10.0),
            "disturbance 2 was refused: force 1e+06 N above 1e+05 N; the run cannot go on without it (step 20 waits "
            "for it)");
}

TEST(LockstepGate, SaysWhatHoldsTheRunFirst) {
  EventLedger disturbances("disturbance", 0);
  LockstepGate gate(disturbances, 100);
  EXPECT_EQ(gate.stall_reason(7, Answers{6, std::nullopt}, 10.0),
            "no command for step 7 from vehicle 1 (last answered step 6), vehicle 2 (no command yet) within 10 s");
  EXPECT_EQ(gate.stall_reason(7, Answers{7, 7}, 10.0), "no time grant from the supervisor within 10 s");
  gate.set_grant(grant(7));
  EXPECT_EQ(gate.stall_reason(7, Answers{7, 7}, 10.0),
            "no time grant covering step 8 within 10 s (granted up to step 7)");
  gate.set_grant(grant(8));
  gate.set_recording(true);
  gate.set_recorded(3);
  EXPECT_EQ(gate.stall_reason(7, Answers{7, 7}, 10.0),
            "the recorder confirmed no row after 2 within 10 s (step 8 waits for it)");
}

}  // namespace
}  // namespace barsim::dds
