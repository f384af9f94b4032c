// barsim map: the analysis on a grid of two of the scenario's numbers,
// written as map.csv and map.json, drawn as map.png by barsim-map-plot
// (tools/plot/barsim_map.py).
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "core/study/campaign_csv.hpp"  // csv_field
#include "core/study/stability_map.hpp"
#include "tools/barsim/child_process.hpp"
#include "tools/barsim/commands.hpp"

namespace barsim::cli {
namespace {

void write_csv(const std::filesystem::path& path, const StabilityMap& map, const std::vector<MapPoint>& points) {
  std::ofstream out(path);
  out << csv_field(map.x().key) << ',' << csv_field(map.y().key) << ",status,hurwitz,max_real_part";
  for (const std::string& c : map.conditions()) out << ',' << csv_field("margin: " + c);
  out << '\n';
  for (const MapPoint& p : points) {
    const bool ok = p.status == "ok";
    out << fmt::format("{},{},{},{},{}", p.x, p.y, csv_field(p.status), ok ? (p.hurwitz ? "1" : "0") : "",
                       ok ? fmt::format("{}", p.max_real_part) : "");
    for (double m : p.margins) out << ',' << (std::isnan(m) ? std::string() : fmt::format("{}", m));
    out << '\n';
  }
  if (!out) throw std::runtime_error(fmt::format("cannot write {}", path.string()));
}

nlohmann::json axis_json(const StabilityMap& map, const MapAxis& a) {
  const std::optional<double> own = map.own_value(a);
  return {{"key", a.key},
          {"lo", a.lo},
          {"hi", a.hi},
          {"n", a.n},
          {"scenario_value", own ? nlohmann::json(*own) : nlohmann::json(nullptr)}};
}

/// Evaluates on `jobs` threads, with a progress bar on stderr unless quiet.
std::vector<MapPoint> evaluate(const StabilityMap& map, int jobs, bool quiet) {
  std::atomic<int> done{0};
  std::vector<MapPoint> points;
  std::thread worker([&] { points = map.evaluate_all(jobs, &done); });
  const int total = map.x().n * map.y().n;
  while (!quiet && done.load() < total) {
    const int k = done.load();
    const int filled = 30 * k / total;
    fmt::print(stderr, "\rbarsim map: [{:<30}] {}/{} points", std::string(static_cast<size_t>(filled), '#'), k, total);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  worker.join();
  if (!quiet) fmt::print(stderr, "\rbarsim map: [{:#<30}] {}/{} points\n", "", total, total);
  return points;
}

MapAxis axis_of(const std::string& text, const char* option) {
  try {
    return parse_map_axis(text);
  } catch (const ScenarioError& e) {
    throw dds::UsageError(fmt::format("{} {}", option, e.what()));
  }
}

/// {x, y, label} of each --mark X,Y[,LABEL]; UsageError for anything else.
nlohmann::json marks_json(const std::vector<std::string>& marks) {
  nlohmann::json out = nlohmann::json::array();
  for (const std::string& m : marks) {
    const size_t first = m.find(','), second = first == std::string::npos ? first : m.find(',', first + 1);
    double x = 0.0, y = 0.0;
    size_t used_x = 0, used_y = 0;
    try {
      const std::string xs = m.substr(0, first), ys = m.substr(first + 1, second - first - 1);
      x = std::stod(xs, &used_x);
      y = std::stod(ys, &used_y);
      if (used_x != xs.size() || used_y != ys.size() || !std::isfinite(x) || !std::isfinite(y)) throw std::exception();
    } catch (const std::exception&) {
      throw dds::UsageError(fmt::format("--mark {}: expected X,Y or X,Y,LABEL with finite numbers X and Y", m));
    }
    out.push_back({{"x", x}, {"y", y}, {"label", second == std::string::npos ? m : m.substr(second + 1)}});
  }
  return out;
}

}  // namespace

int map(const MapOptions& o) {
  const MapAxis x = axis_of(o.x, "--x"), y = axis_of(o.y, "--y");
  const nlohmann::json marks = marks_json(o.marks);
  const ScenarioVariation scenario(o.scenario);
  const StabilityMap map(scenario, x, y, o.setpoint);
  const int jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const auto started = std::chrono::steady_clock::now();
  const std::vector<MapPoint> points = evaluate(map, jobs, o.quiet);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::filesystem::create_directories(o.out);
  write_csv(o.out / "map.csv", map, points);
  int failed = 0, stable = 0;
  for (const MapPoint& p : points) {
    failed += p.status == "ok" ? 0 : 1;
    stable += p.status == "ok" && p.hurwitz ? 1 : 0;
  }
  const nlohmann::json summary{{"scenario", scenario.source()},
                               {"setpoint", o.setpoint},
                               {"metric", o.metric},
                               {"x", axis_json(map, map.x())},
                               {"y", axis_json(map, map.y())},
                               {"conditions", map.conditions()},
                               {"marks", marks},
                               {"points", points.size()},
                               {"hurwitz_points", stable},
                               {"points_not_analysed", failed},
                               {"jobs", jobs},
                               {"seconds", seconds},
                               {"points_per_second", static_cast<double>(points.size()) / seconds}};
  std::ofstream(o.out / "map.json") << summary.dump(2) << '\n';
  if (!o.quiet) {
    fmt::print(stderr, "barsim map: {} points ({} Hurwitz, {} not analysed) in {:.2f} s on {} threads, {}\n",
               points.size(), stable, failed, seconds, jobs, (o.out / "map.csv").string());
  }
  if (o.no_plots) return kExitOk;
  std::vector<std::string> argv{sibling_program("barsim-map-plot").string(), o.out.string()};
  if (o.quiet) argv.push_back("--quiet");
  return run_program(argv) == 0 ? kExitOk : kExitFailure;
}

}  // namespace barsim::cli
