// The plant keeps the recording's batches until the recorder confirms them,
// sends them again when it comes back or when its confirmations stop, and
// says which rows it could not keep.
#include "runtime/protocol/recording_buffer.hpp"

#include <gtest/gtest.h>

namespace barsim::dds {
namespace {

struct State {
  std::int64_t step;
};
using Buffer = RecordingBuffer<State>;
using namespace std::chrono_literals;
const Buffer::Clock::time_point kT0{};

std::vector<std::int64_t> steps(const std::vector<Buffer::SharedBatch>& batches) {
  std::vector<std::int64_t> out;
  for (const auto& b : batches) {
    for (const State& s : *b) out.push_back(s.step);
  }
  return out;
}

void add_steps(Buffer& b, std::int64_t from, std::int64_t to) {
  for (std::int64_t k = from; k <= to; ++k) b.add(State{k}, kT0);
}

TEST(RecordingBuffer, ClosesABatchWhenFullOrOld) {
  Buffer b(4, 100ms, 1000);
  EXPECT_FALSE(b.add(State{0}, kT0));
  EXPECT_FALSE(b.add(State{1}, kT0 + 10ms));
  EXPECT_TRUE(b.add(State{2}, kT0 + 100ms)) << "the oldest state waited max_age";
  add_steps(b, 3, 5);
  EXPECT_TRUE(b.add(State{6}, kT0)) << "full";
  EXPECT_EQ(steps(b.take_unsent()), (std::vector<std::int64_t>{0, 1, 2, 3, 4, 5, 6}));
  EXPECT_FALSE(b.has_unsent());
  b.add(State{7}, kT0);
  b.close();
  EXPECT_EQ(steps(b.take_unsent()), std::vector<std::int64_t>{7});
}

TEST(RecordingBuffer, KeepsWhatTheRecorderHasNotConfirmedAndSendsItAgain) {
  Buffer b(4, 1s, 1000);
  add_steps(b, 0, 11);
  b.take_unsent();
  EXPECT_EQ(b.kept_states(), 12u);
  b.acknowledge(5);  // rows 0..4 recorded: it still needs state 5 (row 5) and on
  EXPECT_EQ(b.kept_states(), 8u) << "the batch 0..3 is dropped, 4..7 still holds state 5";
  b.acknowledge(3);  // an older confirmation changes nothing
  EXPECT_EQ(b.acknowledged(), 5);
  b.resend();  // the recorder came back
  EXPECT_EQ(steps(b.take_unsent()), (std::vector<std::int64_t>{4, 5, 6, 7, 8, 9, 10, 11}));
  b.acknowledge(12);
  EXPECT_EQ(b.kept_states(), 0u);
  EXPECT_TRUE(b.lost().empty());
}

TEST(RecordingBuffer, SendsEverythingAgainWhenTheRecorderConfirmsNothingWhileItCould) {
  // Seen in CI: the recorder's reader dropped and matched again while its
  // status never lapsed for the plant; the rows written in between never came.
  Buffer b(4, 1s, 1000);
  add_steps(b, 0, 11);
  b.take_unsent();
  b.acknowledge(5);
  EXPECT_FALSE(b.resend_if_unconfirmed(kT0, 2s)) << "the timer starts";
  EXPECT_FALSE(b.resend_if_unconfirmed(kT0 + 1900ms, 2s));
  const auto silent = b.resend_if_unconfirmed(kT0 + 2s, 2s);
  ASSERT_TRUE(silent.has_value()) << "rows 5 to 10 could have been confirmed for 2 s";
  EXPECT_EQ(*silent, 2s);
  EXPECT_EQ(steps(b.take_unsent()), (std::vector<std::int64_t>{4, 5, 6, 7, 8, 9, 10, 11}));
  EXPECT_FALSE(b.resend_if_unconfirmed(kT0 + 5900ms, 2s)) << "the next wait is twice as long";
  EXPECT_TRUE(b.resend_if_unconfirmed(kT0 + 6s, 2s));
  b.take_unsent();
  EXPECT_FALSE(b.resend_if_unconfirmed(kT0 + 13900ms, 2s)) << "then four times";
  EXPECT_TRUE(b.resend_if_unconfirmed(kT0 + 14s, 2s));
  b.take_unsent();
  b.acknowledge(8);  // a confirmation: the timer starts over, at 2 s
  EXPECT_FALSE(b.resend_if_unconfirmed(kT0 + 15s, 2s));
  EXPECT_FALSE(b.resend_if_unconfirmed(kT0 + 16900ms, 2s));
  EXPECT_TRUE(b.resend_if_unconfirmed(kT0 + 17s, 2s));
}

TEST(RecordingBuffer, DoesNotResendWhatTheRecorderCannotConfirmYet) {
  // Row k needs state k+1: sent the states up to 11, the recorder can confirm
  // rows 0 to 10 and no more, however long the run pauses (a lost vehicle).
  Buffer b(4, 1s, 1000);
  add_steps(b, 0, 11);
  b.take_unsent();
  b.acknowledge(11);
  EXPECT_FALSE(b.resend_if_unconfirmed(kT0, 2s));
  EXPECT_FALSE(b.resend_if_unconfirmed(kT0 + 60s, 2s));
  add_steps(b, 12, 13);  // in the open batch, not sent: nothing to wait for either
  EXPECT_FALSE(b.resend_if_unconfirmed(kT0 + 120s, 2s));
  EXPECT_FALSE(b.has_unsent());
}

TEST(RecordingBuffer, SaysWhichStatesItCouldNotKeep) {
  Buffer b(4, 1s, 8);  // two batches
  add_steps(b, 0, 7);
  b.acknowledge(2);
  add_steps(b, 8, 15);  // the recorder is away: the oldest batches go
  ASSERT_EQ(b.lost().size(), 1u);
  EXPECT_EQ(b.lost()[0].first, 2) << "states 0 and 1 were confirmed";
  EXPECT_EQ(b.lost()[0].last, 7);
  EXPECT_EQ(b.kept_states(), 8u);
  add_steps(b, 16, 19);
  EXPECT_EQ(b.lost().size(), 1u) << "one gap grows";
  EXPECT_EQ(b.lost()[0].last, 11);
  b.acknowledge(16);  // back, and caught up
  add_steps(b, 20, 31);
  ASSERT_EQ(b.lost().size(), 2u) << "a second absence is a second gap";
  EXPECT_EQ(b.lost()[1].first, 16);
  EXPECT_EQ(b.lost()[1].last, 23);
}

}  // namespace
}  // namespace barsim::dds
