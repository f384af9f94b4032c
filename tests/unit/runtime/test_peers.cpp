#include "runtime/peers.hpp"

#include <gtest/gtest.h>

namespace barsim::dds {
namespace {

barsim_msg_Status status(int role, int id, int phase, const char* origin, const char* message = "") {
  barsim_msg_Status s{};
  s.role = role;
  s.id = id;
  s.phase = phase;
  s.origin = const_cast<char*>(origin);
  s.message = const_cast<char*>(message);
  return s;
}

dds_sample_info_t from_writer(dds_instance_handle_t writer) {
  dds_sample_info_t info{};
  info.publication_handle = writer;
  info.valid_data = true;
  return info;
}

TEST(Peers, TracksPhasesPerRoleAndId) {
  PeerTable t;
  EXPECT_FALSE(t.update(status(barsim_msg_ROLE_AGENT, 1, barsim_msg_PHASE_READY, "1@a"), from_writer(10)));
  EXPECT_TRUE(t.in_phase(barsim_msg_ROLE_AGENT, 1, {barsim_msg_PHASE_READY}));
  EXPECT_FALSE(t.in_phase(barsim_msg_ROLE_AGENT, 2, {barsim_msg_PHASE_READY}));
  t.update(status(barsim_msg_ROLE_AGENT, 1, barsim_msg_PHASE_RUNNING, "1@a"), from_writer(10));
  EXPECT_TRUE(t.in_phase(barsim_msg_ROLE_AGENT, 1, {barsim_msg_PHASE_READY, barsim_msg_PHASE_RUNNING}));
  EXPECT_EQ(t.find(barsim_msg_ROLE_AGENT, 1)->origin, "1@a");
}

TEST(Peers, TwoLiveProcessesClaimingOneRoleAreReportedByOrigin) {
  PeerTable t;
  t.update(status(barsim_msg_ROLE_AGENT, 2, barsim_msg_PHASE_READY, "100@host"), from_writer(10));
  const auto clash = t.update(status(barsim_msg_ROLE_AGENT, 2, barsim_msg_PHASE_READY, "200@host"), from_writer(11));
  ASSERT_TRUE(clash.has_value());
  EXPECT_EQ(clash->first, "100@host");
  EXPECT_EQ(clash->second, "200@host");
}

TEST(Peers, AFinishedProcessMayBeFollowedByAnother) {
  PeerTable t;
  t.update(status(barsim_msg_ROLE_AGENT, 2, barsim_msg_PHASE_DONE, "100@host"), from_writer(10));
  EXPECT_FALSE(t.update(status(barsim_msg_ROLE_AGENT, 2, barsim_msg_PHASE_READY, "200@host"), from_writer(11)));
  EXPECT_EQ(t.find(barsim_msg_ROLE_AGENT, 2)->origin, "200@host");
}

TEST(Peers, ReportsTheFirstFailure) {
  PeerTable t;
  EXPECT_FALSE(t.failure());
  t.update(status(barsim_msg_ROLE_PLANT, 0, barsim_msg_PHASE_FAILED, "1@a", "no command for step 3"),
           from_writer(10));
  EXPECT_EQ(*t.failure(), "plant failed: no command for step 3");
  EXPECT_EQ(role_name(barsim_msg_ROLE_AGENT, 2), "agent 2");
}

}  // namespace
}  // namespace barsim::dds
