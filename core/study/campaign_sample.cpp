// A campaign's samples: their scenarios, their runs and their verdicts. No
// equation of the paper: the thrust tilt is the angle between f_j and the
// world's vertical e3.

#include "core/study/campaign_sample.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/model/units.hpp"
#include "core/run/closed_loop.hpp"
#include "core/run/run_summary.hpp"
#include "core/run/trajectory_rows.hpp"
#include "core/study/sha256.hpp"

namespace barsim {
namespace {

/// [deg] the angle of a thrust from the world's z axis.
double tilt_deg(const Vector3& thrust) {
  return std::atan2(std::hypot(thrust(0), thrust(1)), thrust(2)) * kDegreesPerRadian;
}

/// The longest settling time of the judged setpoint phases (the start one
/// too); none when one did not settle or none was judged.
std::optional<double> settling_time(const RunSummary& s) {
  std::optional<double> longest;
  for (const PhaseSummary& p : s.phases) {
    if (!p.judged || p.kind == "disturbance") continue;
    if (!p.settled || !p.settling_time) return std::nullopt;
    longest = std::max(longest.value_or(0.0), *p.settling_time);
  }
  return longest;
}

SampleMetrics metrics_of(const RunSummary& s, double max_tilt_deg) {
  SampleMetrics m;
  m.converged = s.converged;
  m.min_tension = std::min(s.vehicle[0].min_tension, s.vehicle[1].min_tension);
  m.max_tilt_deg = max_tilt_deg;
  m.settling_time = settling_time(s);
  m.final_position_error = s.final_position_error;
  return m;
}

}  // namespace

SampleRun run_sample(const Scenario& scenario, bool digest_rows) {
  TrajectoryRows rows(scenario);
  RunSummaryBuilder summary(scenario);
  Sha256 digest;
  if (digest_rows) digest.update(rows.header());
  fmt::memory_buffer line;
  double max_tilt_deg = 0.0;
  ClosedLoopSimulation loop(scenario);
  SampleRun run;
  try {
    const std::optional<PhysicsFault> fault = loop.run([&](const StepRecord& record) {
      line.clear();
      if (digest_rows && rows.append(record, line)) digest.update(std::string_view(line.data(), line.size()));
      summary.add(record);
      for (const VehicleCommand& c : record.command) max_tilt_deg = std::max(max_tilt_deg, tilt_deg(c.thrust));
    });
    if (fault) {
      run.outcome = SampleOutcome::kStopped;
      run.reason = fault->message;
    }
  } catch (const std::runtime_error& e) {  // what would end barsim sim with an error
    run.outcome = SampleOutcome::kStopped;
    run.reason = e.what();
  }
  run.metrics = metrics_of(summary.finish(), max_tilt_deg);
  if (digest_rows) run.trajectory_sha256 = digest.hex();
  return run;
}

bool meets(const CampaignCriteria& c, SampleOutcome outcome, const SampleMetrics& m) {
  if (outcome != SampleOutcome::kCompleted) return false;
  if (c.converged && !m.converged) return false;
  if (c.min_tension && !(m.min_tension >= *c.min_tension)) return false;
  if (c.max_tilt_deg && !(m.max_tilt_deg <= *c.max_tilt_deg)) return false;
  if (c.settled_within && !(m.settling_time && *m.settling_time <= *c.settled_within)) return false;
  return true;
}

Campaign::Campaign(CampaignSpec spec, std::string_view scenario_text)
    : spec_(std::move(spec)), base_(scenario_text, kCampaignScenarioName) {
  for (VarySpec& v : spec_.vary) {
    const toml::node* own = nullptr;
    try {
      own = base_.value_node(v.key);
    } catch (const ScenarioError& e) {
      throw CampaignError(fmt::format("{}: {}", spec_.where(v), e.what()));
    }
    if (v.distribution == Distribution::kRelativeNormal) {
      if (own == nullptr || !own->is_number()) {
        throw CampaignError(fmt::format("{}: relative_normal needs the scenario's own number for the key; {} {}",
                                        spec_.where(v), kCampaignScenarioName,
                                        own == nullptr ? "does not set it" : "sets it to " + toml_text(*own)));
      }
      v.own_value = own->value<double>().value_or(0.0);
    }
    switch (v.distribution) {
      case Distribution::kUniform:
        check_value(v, toml::value<double>(v.low));
        check_value(v, toml::value<double>(v.high));
        break;
      case Distribution::kNormal:
        check_value(v, toml::value<double>(v.mean));
        break;
      case Distribution::kRelativeNormal:
        check_value(v, toml::value<double>(v.own_value));
        break;
      case Distribution::kChoice:
      case Distribution::kList:
        for (const toml::node& value : v.values) check_value(v, value);
        break;
    }
  }
}

void Campaign::check_value(const VarySpec& v, const toml::node& value) const {
  try {
    (void)base_.scenario_of(base_.table_with({KeyNode{v.key, &value}}));
  } catch (const ScenarioError& e) {
    throw CampaignError(fmt::format("{}: the value {} makes the scenario refuse itself: {}", spec_.where(v),
                                    toml_text(value), e.what()));
  }
}

toml::table Campaign::sample_table(const SampleDraw& draw) const {
  std::vector<KeyNode> values;
  for (std::size_t i = 0; i < spec_.vary.size(); ++i) values.emplace_back(spec_.vary[i].key, draw.values.get(i));
  toml::table root = base_.table_with(values);
  toml::node* meta = root.get("scenario");
  if (meta == nullptr) meta = &root.insert_or_assign("scenario", toml::table{}).first->second;
  if (toml::table* t = meta->as_table()) t->insert_or_assign("seed", static_cast<std::int64_t>(draw.seed));
  return root;
}

std::string Campaign::sample_text(std::int64_t k) const {
  std::ostringstream out;
  out << "# sample " << k << " of a campaign (barsim campaign scenario DIR " << k << ")\n"
      << toml::toml_formatter(sample_table(draw(k))) << '\n';
  return out.str();
}

CampaignRow Campaign::row(std::int64_t k) const {
  const SampleDraw d = draw(k);
  CampaignRow row;
  row.sample = k;
  row.seed = d.seed;
  for (const toml::node& value : d.values) row.values.push_back(varied_value(value));
  std::optional<Scenario> scenario;
  try {
    scenario.emplace(base_.scenario_of(sample_table(d)));
  } catch (const ScenarioError& e) {
    row.outcome = SampleOutcome::kRefused;
    row.reason = e.what();
    return row;
  }
  SampleRun run = run_sample(*scenario, spec_.digest);
  row.outcome = run.outcome;
  row.reason = std::move(run.reason);
  row.success = meets(spec_.criteria, run.outcome, run.metrics);
  row.metrics = run.metrics;
  row.trajectory_sha256 = std::move(run.trajectory_sha256);
  return row;
}

}  // namespace barsim
