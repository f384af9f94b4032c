// The middleware interface as the nodes rely on it, on every middleware
// barsim is built with (open_participant), over each one's loopback config,
// one domain per test and middleware: late joiners get every event, runs do
// not see each other, readers wake the node's wait or run on the delivery
// thread, a writer's instances go not-alive when it leaves, acknowledgements
// are awaited.
#include "runtime/transport/middleware.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "runtime/protocol/watchdog.hpp"
#include "tests/unit/runtime/middleware_support.hpp"

namespace barsim::dds {
namespace {

/// A participant of `middleware` in the run; domains 211-216 for Cyclone, 224-229 for Fast DDS.
std::unique_ptr<Participant> participant_in(Middleware middleware, int test, const std::string& run_id = "test") {
  const int domain = (middleware == Middleware::kFastdds ? 224 : 211) + test;
  std::unique_ptr<Participant> p =
      open_participant({domain, test::loopback_config_text(middleware), 1.0, middleware, {}});
  p->join_run(run_partition(run_id));
  return p;
}

class OnEachMiddleware : public testing::TestWithParam<Middleware> {
 protected:
  std::unique_ptr<Participant> participant(int test, const std::string& run_id = "test") const {
    return participant_in(GetParam(), test, run_id);
  }
};

using test::take_until;

SetpointEvent setpoint(std::uint32_t sequence) {
  SetpointEvent e;
  e.sequence = sequence;
  e.label = "number " + std::to_string(sequence);
  return e;
}

TEST_P(OnEachMiddleware, AReaderCreatedLateGetsEveryEventIssuedBefore) {
  // A restarted agent must get setpoint 1 as well as setpoint 2 (Cyclone
  // keeps only the last sample for late joiners unless told otherwise).
  auto p = participant(0);
  auto setpoints = p->create_writer(kSetpointTopic, 0.0);
  for (std::uint32_t k = 1; k <= 3; ++k) setpoints->write(setpoint(k));
  std::vector<std::uint32_t> received;
  std::vector<std::string> labels;
  auto late = p->create_reader(kSetpointTopic, {.wake = Wake::kBatch}, [&](const SetpointEvent& e, const SampleInfo&) {
    received.push_back(e.sequence);
    labels.push_back(e.label);
  });
  take_until(*late, [&] { return received.size() >= 3; });
  EXPECT_EQ(received, (std::vector<std::uint32_t>{1, 2, 3}));
  EXPECT_EQ(labels.back(), "number 3");
}

TEST_P(OnEachMiddleware, TwoRunsOnOneDomainDoNotSeeEachOthersSamples) {
  // Each run's topics are in its own partition: a reader of run B never
  // matches run A's writer, though both are on one domain.
  auto a = participant(1, "run-a");
  auto b = participant(1, "run-b");
  std::vector<std::int64_t> seen_a, seen_b;
  auto writer_a = a->create_writer(kProgressTopic, 0.0);
  auto reader_a = a->create_reader(kProgressTopic, {.wake = Wake::kBatch},
                                   [&](const Progress& m, const SampleInfo&) { seen_a.push_back(m.step); });
  auto reader_b = b->create_reader(kProgressTopic, {.wake = Wake::kBatch},
                                   [&](const Progress& m, const SampleInfo&) { seen_b.push_back(m.step); });
  writer_a->write(Progress{7, 0.07});
  take_until(*reader_a, [&] { return !seen_a.empty(); });
  reader_b->take();
  EXPECT_EQ(seen_a, (std::vector<std::int64_t>{7}));
  EXPECT_TRUE(seen_b.empty());
  EXPECT_EQ(writer_a->matched(), 1);
  EXPECT_EQ(reader_b->matched(), 0);
}

TEST_P(OnEachMiddleware, AnOnDataReaderEndsTheWaitAndIsNamed) {
  auto p = participant(2);
  std::vector<TimeGrant> grants;
  auto reader = p->create_reader(kGrantTopic, {.wake = Wake::kOnData}, [&](const TimeGrant& g, const SampleInfo& info) {
    EXPECT_TRUE(info.valid_data);
    EXPECT_TRUE(info.alive);
    grants.push_back(g);
  });
  auto writer = p->create_writer(kGrantTopic, 0.0);
  writer->write(TimeGrant{40, 0.4, 1, 0});
  std::vector<Reader*> ready;
  Watchdog watchdog(10.0);
  while (ready.empty() && !watchdog.expired()) ready = p->wait(1.0);
  ASSERT_EQ(ready.size(), 1u);
  EXPECT_EQ(ready.front(), reader.get());
  EXPECT_EQ(ready.front()->take(), 1);
  ASSERT_EQ(grants.size(), 1u);
  EXPECT_EQ(grants[0].horizon_step, 40);
  EXPECT_EQ(grants[0].setpoints_issued, 1u);
}

TEST_P(OnEachMiddleware, WakeEndsTheWaitFromAnotherThread) {
  auto p = participant(3);
  const auto start = std::chrono::steady_clock::now();
  std::thread waker([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    p->wake();
  });
  const std::vector<Reader*> ready = p->wait(30.0);
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  waker.join();
  EXPECT_TRUE(ready.empty());
  EXPECT_LT(waited, 20.0);  // woken, not timed out
}

TEST_P(OnEachMiddleware, AListenerTakesSamplesAsTheyArriveUntilStopped) {
  auto p = participant(4);
  auto other = participant(4);  // the writer's: a listener in the writer's own participant may run on its thread
  std::atomic<int> delivered{0};
  ReaderOptions options{.wake = Wake::kListener};
  options.on_data = [&](Reader& r) { return r.take() >= 0; };
  auto reader = p->create_reader(kCommand2Topic, std::move(options), [&](const CommandSample& c, const SampleInfo&) {
    EXPECT_EQ(c.vehicle_id, 2);
    ++delivered;
  });
  // Vehicle 1's commands are another topic of the same type: its reader matches no writer of vehicle 2's.
  int on_vehicle_1 = 0;
  auto reader_1 = p->create_reader(kCommand1Topic, {.wake = Wake::kBatch},
                                   [&](const CommandSample&, const SampleInfo&) { ++on_vehicle_1; });
  auto writer = other->create_writer(kCommand2Topic, 0.0);
  Watchdog match(10.0);
  while (writer->matched() < 1 && !match.expired()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(writer->matched(), 1);
  writer->write(CommandSample{2, 5, 1, {}});
  Watchdog watchdog(10.0);
  while (delivered.load() == 0 && !watchdog.expired()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(delivered.load(), 1);  // nobody called take() but the listener
  p->stop_listeners();
  writer->write(CommandSample{2, 6, 1, {}});
  EXPECT_TRUE(writer->wait_for_acks(10.0));
  EXPECT_EQ(delivered.load(), 1);  // no listener any more: the sample waits in the reader
  EXPECT_EQ(reader->take(), 1);
  EXPECT_EQ(delivered.load(), 2);
  EXPECT_EQ(reader_1->take(), 0);
  EXPECT_EQ(on_vehicle_1, 0);
  EXPECT_EQ(reader_1->matched(), 0);
}

TEST_P(OnEachMiddleware, AWritersInstancesGoNotAliveWhenItLeaves) {
  auto p = participant(5);
  std::vector<std::pair<StatusMessage, SampleInfo>> seen;
  auto reader = p->create_reader(kStatusTopic, {.wake = Wake::kBatch, .state_changes = true},
                                 [&](const StatusMessage& m, const SampleInfo& info) { seen.emplace_back(m, info); });
  auto writer = p->create_writer(kStatusTopic, 1.0);
  writer->write(StatusMessage{Role::kRecorder, 0, 5, Phase::kReady, 0, "2@h", "recording"});
  take_until(*reader, [&] { return !seen.empty(); });
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_TRUE(seen[0].second.alive);
  EXPECT_EQ(seen[0].first.message, "recording");
  EXPECT_GT(seen[0].second.source_time_ns, 0);
  writer.reset();
  take_until(*reader, [&] { return seen.size() >= 2; });
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_FALSE(seen[1].second.alive);
  EXPECT_EQ(seen[1].first.role, Role::kRecorder);  // the key fields say whose status it was
  EXPECT_EQ(seen[1].first.incarnation, 5u);
}

INSTANTIATE_TEST_SUITE_P(Middleware, OnEachMiddleware, testing::ValuesIn(kMiddlewares),
                         [](const testing::TestParamInfo<Middleware>& param) {
                           return std::string(middleware_name(param.param));
                         });

}  // namespace
}  // namespace barsim::dds
