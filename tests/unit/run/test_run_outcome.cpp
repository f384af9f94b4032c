#include "core/run/run_outcome.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace barsim {
namespace {

TEST(RunOutcome, EveryStatusRoundTripsThroughSummaryJsonAsItsBareWord) {
  const std::vector<RunIncident> incidents{{2000, 2.0, "lost", 2, 0.35, "vehicle 2's agent 4312@host was lost"},
                                           {2250, 2.25, "died", 2, 0.0, "agent 2 (4312@host) died at step 2250"}};
  const std::vector<std::pair<RunOutcome, std::string>> cases{
      {RunOutcome::completed(), "completed"},
      {RunOutcome{RunStatus::kFailed, "agent 2", "killed", incidents}, "failed"},
      {RunOutcome::failed(std::nullopt, "no progress for 45 s"), "failed"},
      {RunOutcome::stopped("cable 1 went slack"), "stopped"},
      {RunOutcome::interrupted(), "interrupted"},
      {RunOutcome::stalled(), "stalled"},
  };
  for (const auto& [written, word] : cases) {
    const nlohmann::json j = to_json(written);
    EXPECT_EQ(j.at("status"), word);
    EXPECT_EQ(status_name(written.status), word);
    EXPECT_EQ(j.at("incidents").size(), written.incidents.size());
    EXPECT_EQ(outcome_from_json(j), written) << word;
    // As a summary.json holds it: among the summary's other keys, through text.
    nlohmann::json summary = {{"steps", 100}, {"rows", 101}};
    summary.update(j);
    EXPECT_EQ(outcome_from_json(nlohmann::json::parse(summary.dump(2))), written) << word;
  }
}

TEST(RunOutcome, AbsentProcessAndReasonAreNull) {
  const nlohmann::json j = to_json(RunOutcome::stopped("cable 1 went slack"));
  EXPECT_TRUE(j.at("failed_process").is_null());
  EXPECT_EQ(j.at("reason"), "cable 1 went slack");
  EXPECT_TRUE(to_json(RunOutcome::completed()).at("reason").is_null());
}

TEST(RunOutcome, TheTextIsTheWordThenTheReason) {
  EXPECT_EQ(status_text(RunOutcome::completed()), "completed");
  EXPECT_EQ(status_text(RunOutcome::interrupted()), "interrupted");
  EXPECT_EQ(status_text(RunOutcome::failed("plant", "the plant is gone")), "failed: the plant is gone");
  EXPECT_EQ(status_text(RunOutcome::stopped("cable 1 went slack")), "stopped: cable 1 went slack");
}

void expect_refused(const nlohmann::json& summary, const std::string& message) {
  try {
    outcome_from_json(summary);
    ADD_FAILURE() << "accepted " << summary.dump();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

TEST(RunOutcome, ASummaryWithoutAnOutcomeIsRefusedNamingTheKey) {
  nlohmann::json summary = to_json(RunOutcome::completed());
  summary["status"] = "failed: the plant is gone";  // a sentence, not a status word
  expect_refused(summary, R"(summary.json: "status" is "failed: the plant is gone"; expected completed, failed, )"
                          "stopped, interrupted or stalled");
  summary["status"] = 3;
  expect_refused(summary, R"(summary.json: "status" is 3; expected a status word)");
  summary = to_json(RunOutcome::completed());
  summary.erase("incidents");
  expect_refused(summary, R"(summary.json: "incidents" is missing; expected an array)");
  summary = to_json(RunOutcome::completed());
  summary["failed_process"] = 2;
  expect_refused(summary, R"(summary.json: "failed_process" is 2; expected a string or null)");
}

}  // namespace
}  // namespace barsim
