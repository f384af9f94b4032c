// A campaign's samples: draws that depend on (seed, K) alone, list and
// choice, refused scenarios as results, the digest of exactly the
// trajectory.csv barsim sim writes for a sample, and campaign.csv read back.
#include "core/study/campaign_sample.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/run/closed_loop.hpp"
#include "core/run/run_recorder.hpp"
#include "core/study/campaign_csv.hpp"
#include "core/study/sha256.hpp"

namespace barsim {
namespace {

using testing::HasSubstr;

std::filesystem::path scenarios() {
  return std::filesystem::path(BARSIM_SOURCE_DIR) / "tests" / "integration" / "scenarios";
}

std::string text_of(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

Campaign campaign_of(const std::string& vary, std::uint64_t seed = 3, int samples = 40) {
  const std::string text = fmt::format("scenario = \"quick.toml\"\nsamples = {}\nseed = {}\n{}", samples, seed, vary);
  return Campaign(parse_campaign(text, "c.toml", scenarios()), text_of(scenarios() / "quick.toml"));
}

const std::string kMassAndGain =
    "[[vary]]\nkey = \"world.bar.mass\"\ndistribution = \"uniform\"\nlow = 1.0\nhigh = 2.0\n"
    "[[vary]]\nkey = \"control.k_r\"\ndistribution = \"relative_normal\"\nstd = 0.1\n";

double number(const SampleDraw& d, std::size_t i) { return d.values.get(i)->value<double>().value(); }

TEST(CampaignDraw, DependsOnTheSeedAndTheSampleOnly) {
  const Campaign a = campaign_of(kMassAndGain, 3, 40);
  const Campaign more = campaign_of(kMassAndGain, 3, 4000);
  const Campaign other_seed = campaign_of(kMassAndGain, 4, 40);
  EXPECT_EQ(number(a.draw(7), 0), number(more.draw(7), 0));
  EXPECT_EQ(number(a.draw(7), 1), number(more.draw(7), 1));
  EXPECT_EQ(a.draw(7).seed, more.draw(7).seed);
  EXPECT_EQ(number(a.draw(7), 0), number(a.draw(7), 0));
  EXPECT_NE(number(a.draw(7), 0), number(a.draw(8), 0));
  EXPECT_NE(number(a.draw(7), 0), number(other_seed.draw(7), 0));
  EXPECT_NE(a.draw(7).seed, a.draw(8).seed);
  // A [[vary]] draws from its own slot: the first key's values do not depend on a second.
  const Campaign one =
      campaign_of("[[vary]]\nkey = \"world.bar.mass\"\ndistribution = \"uniform\"\nlow = 1.0\nhigh = 2.0\n");
  EXPECT_EQ(number(one.draw(7), 0), number(a.draw(7), 0));
  for (int k = 0; k < 40; ++k) {
    const double mass = number(a.draw(k), 0);
    EXPECT_GE(mass, 1.0);
    EXPECT_LT(mass, 2.0);
    EXPECT_NEAR(number(a.draw(k), 1), 6.0, 6.0 * 0.1 * 5) << "relative to quick.toml's k_r = 6";
  }
}

TEST(CampaignDraw, ListTakesTheValuesInTurnAndChoicePicksAmongThem) {
  const Campaign c = campaign_of(
      "[[vary]]\nkey = \"simulation.duration\"\ndistribution = \"list\"\nvalues = [1.0, 2, 3.5]\n"
      "[[vary]]\nkey = \"world.vehicle.1.drag_model\"\ndistribution = \"choice\"\nvalues = [\"linear\", "
      "\"quadratic\"]\n");
  std::set<std::string> picked;
  for (int k = 0; k < 40; ++k) {
    const SampleDraw d = c.draw(k);
    EXPECT_EQ(d.values.get(0)->value<double>(), (std::vector<double>{1.0, 2.0, 3.5})[static_cast<std::size_t>(k % 3)]);
    picked.insert(d.values.get(1)->value<std::string>().value());
  }
  EXPECT_EQ(picked, (std::set<std::string>{"linear", "quadratic"}));
  const CampaignRow row = c.row(1);
  EXPECT_EQ(row.values[0].text, "2");
  EXPECT_EQ(row.values[0].number, 2.0);
  EXPECT_THAT(row.values[1].text, testing::AnyOf("\"linear\"", "\"quadratic\""));
  EXPECT_FALSE(row.values[1].number);
}

TEST(CampaignSample, RecordsARefusedScenarioAsRefused) {
  const Campaign c = campaign_of(
      "[[vary]]\nkey = \"simulation.duration\"\ndistribution = \"list\"\nvalues = [0.5]\n"
      "[[vary]]\nkey = \"world.bar.mass\"\ndistribution = \"normal\"\nmean = 1.48\nstd = 1.5\n");
  int refused = 0;
  for (int k = 0; k < 20; ++k) {
    const CampaignRow row = c.row(k);
    if (row.values[1].number.value() > 0.0) {
      EXPECT_NE(row.outcome, SampleOutcome::kRefused);
      continue;
    }
    ++refused;
    EXPECT_EQ(row.outcome, SampleOutcome::kRefused);
    EXPECT_THAT(row.reason, HasSubstr("world.bar.mass"));
    EXPECT_FALSE(row.metrics);
    EXPECT_FALSE(row.success);
    EXPECT_EQ(row.trajectory_sha256, "");
  }
  EXPECT_GT(refused, 0) << "a normal of std 1.5 about 1.48 goes negative in about one sample in six";
}

TEST(CampaignSample, DigestIsTheShaOfTheTrajectoryBarsimSimWrites) {
  // Decimated rows (record_every 3) carry the impulses of the steps between.
  const Campaign c = campaign_of(kMassAndGain +
                                 "[[vary]]\nkey = \"simulation.record_every\"\ndistribution = \"list\"\nvalues = [3]\n"
                                 "[criteria]\nconverged = true\nmin_tension = 1.0\n");
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "campaign_digest";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "sample.toml";
  std::ofstream(file) << c.sample_text(5);
  const Scenario s = load_scenario(file);  // as barsim sim reads the printed text
  EXPECT_EQ(s.simulation.seed, c.draw(5).seed);
  EXPECT_EQ(s.model.m(), number(c.draw(5), 0));
  {
    RunRecorder recorder(s, dir / "run");
    ClosedLoopSimulation loop(s);
    EXPECT_FALSE(loop.run([&](const StepRecord& r) { recorder.add(r); }));
    recorder.finish(RunOutcome::completed(), nlohmann::json::object());
  }
  Sha256 digest;
  digest.update(text_of(dir / "run" / "trajectory.csv"));
  const CampaignRow row = c.row(5);
  EXPECT_EQ(row.outcome, SampleOutcome::kCompleted);
  EXPECT_EQ(row.trajectory_sha256, digest.hex());
  ASSERT_TRUE(row.metrics);
  EXPECT_GT(row.metrics->min_tension, 1.0);
  EXPECT_EQ(row.success, row.metrics->converged);
}

TEST(CampaignSample, SucceedsWhenCompletedAndEveryCriterionIsMet) {
  const SampleMetrics m{true, 2.0, 20.0, 5.0, 1e-4};
  CampaignCriteria c{true, 1.0, 30.0, 8.0};
  EXPECT_TRUE(meets(c, SampleOutcome::kCompleted, m));
  EXPECT_FALSE(meets(c, SampleOutcome::kStopped, m));
  EXPECT_FALSE(meets(c, SampleOutcome::kCompleted, SampleMetrics{false, 2.0, 20.0, 5.0, 1e-4}));
  EXPECT_FALSE(meets(c, SampleOutcome::kCompleted, SampleMetrics{true, 0.5, 20.0, 5.0, 1e-4}));
  EXPECT_FALSE(meets(c, SampleOutcome::kCompleted, SampleMetrics{true, 2.0, 31.0, 5.0, 1e-4}));
  EXPECT_FALSE(meets(c, SampleOutcome::kCompleted, SampleMetrics{true, 2.0, 20.0, 9.0, 1e-4}));
  EXPECT_FALSE(meets(c, SampleOutcome::kCompleted, SampleMetrics{true, 2.0, 20.0, std::nullopt, 1e-4}))
      << "a phase that did not settle";
  EXPECT_TRUE(meets(CampaignCriteria{}, SampleOutcome::kCompleted, SampleMetrics{false, -1.0, 80.0, std::nullopt, 1.0}))
      << "no criteria: completed is enough";
}

TEST(Sha256, HashesAsFips180) {
  Sha256 d;
  d.update("ab");
  d.update("c");
  EXPECT_EQ(d.hex(), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(CampaignCsv, ReadsBackWhatItWrites) {
  CampaignRow done;
  done.sample = 3;
  done.seed = 9'000'000'000'000'000'001ULL;
  done.values = {
      {"1.2345678901234567", 1.2345678901234567}, {"\"kalman\"", std::nullopt}, {"[0.0, 1.0]", std::nullopt}};
  done.outcome = SampleOutcome::kCompleted;
  done.metrics = SampleMetrics{true, 2.5, 12.25, std::nullopt, 1e-5};
  done.success = true;
  done.trajectory_sha256 = std::string(64, 'a');
  CampaignRow refused;
  refused.sample = 4;
  refused.values = {{"-0.5", -0.5}, {"true", 1.0}, {"[]", std::nullopt}};
  refused.outcome = SampleOutcome::kRefused;
  refused.reason = "scenario.toml: mass = -0.5 is invalid, \"expected\" > 0\nsecond line";
  const std::vector<std::string> keys{"world.bar.mass", "sensing.estimator", "a,b"};
  std::string text = campaign_csv_header(keys);
  EXPECT_EQ(text,
            "sample,seed,world.bar.mass,sensing.estimator,\"a,b\",outcome,reason,converged,min_tension,max_tilt_deg,"
            "settling_time,final_position_error,success,trajectory_sha256\n");
  append_campaign_row(text, done);
  append_campaign_row(text, refused);
  EXPECT_THAT(text,
              HasSubstr("\n3,9000000000000000001,1.2345678901234567,\"\"\"kalman\"\"\",\"[0.0, 1.0]\",completed,,1,"
                        "2.5,12.25,,1e-05,1," +
                        std::string(64, 'a') + "\n"));
  EXPECT_THAT(text, HasSubstr("\n4,0,-0.5,true,[],refused,\"scenario.toml: mass = -0.5 is invalid, \"\"expected\"\" > "
                              "0\nsecond line\",,,,,,0,\n"));
  const std::vector<CampaignRow> rows = parse_campaign_csv(text, keys, "parts/x.csv");
  ASSERT_EQ(rows.size(), 2u);
  std::string again = campaign_csv_header(keys);
  for (const CampaignRow& r : rows) append_campaign_row(again, r);
  EXPECT_EQ(again, text);
  EXPECT_EQ(rows[0].values[0].number, 1.2345678901234567);
  EXPECT_EQ(rows[1].values[1].number, 1.0);
  EXPECT_FALSE(rows[1].metrics);
  EXPECT_EQ(rows[1].reason, refused.reason);
  EXPECT_THROW(parse_campaign_csv(text.substr(0, text.size() - 1), keys, "x"), CampaignError) << "a cut last line";
  EXPECT_THROW(parse_campaign_csv("sample,seed\n", keys, "x"), CampaignError) << "another header";
}

}  // namespace
}  // namespace barsim
