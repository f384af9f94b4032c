// The topics of a run's MCAP file, stamped with simulated time: nanoseconds
// since the run's start, log time and publish time alike. No equation.

#include "tools/mcap/run_export.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "core/run/file_text.hpp"
#include "core/scenario/scenario.hpp"
#include "tools/mcap/ros_messages.hpp"
#include "tools/mcap/run_scene.hpp"
#include "tools/mcap/trajectory_table.hpp"

namespace barsim::mcap {
namespace {

namespace fs = std::filesystem;

Timestamp nanoseconds(double t_s) { return t_s <= 0.0 ? 0 : static_cast<Timestamp>(std::llround(t_s * 1e9)); }

/// The fields of one line of events.csv (RFC 4180: a quoted field may hold commas and doubled quotes).
std::vector<std::string> csv_fields(std::string_view line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t k = 0; k < line.size(); ++k) {
    const char c = line[k];
    if (quoted && c == '"' && k + 1 < line.size() && line[k + 1] == '"') {
      fields.back().push_back('"');
      ++k;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.emplace_back();
    } else {
      fields.back().push_back(c);
    }
  }
  return fields;
}

LogLevel event_level(std::string_view kind) {
  if (kind == "setpoint" || kind == "applied" || kind == "disturbance") return LogLevel::kInfo;
  if (kind == "fault" || kind == "died") return LogLevel::kError;
  return LogLevel::kWarn;  // a cable gone slack or taut again, an incident of the run
}

/// The channels of the file, by topic.
struct Channels {
  std::uint16_t trajectory, bar, vehicle1, vehicle2, setpoint, error, tf, scene, events, rosout;
};

Channels add_channels(McapWriter& w, const TrajectoryTable& table) {
  const auto ros = [&w](std::string_view type, const std::string& text) { return w.add_schema(type, "ros2msg", text); };
  const std::uint16_t row = ros("barsim_msgs/msg/TrajectoryRow", trajectory_row_schema(table.columns()));
  const std::uint16_t pose = ros("geometry_msgs/msg/PoseStamped", pose_stamped_schema());
  const std::uint16_t vector = ros("geometry_msgs/msg/Vector3Stamped", vector3_stamped_schema());
  const std::uint16_t tf = ros("tf2_msgs/msg/TFMessage", tf_message_schema());
  const std::uint16_t markers = ros("visualization_msgs/msg/MarkerArray", marker_array_schema());
  const std::uint16_t log = ros("rcl_interfaces/msg/Log", log_schema());
  const auto channel = [&w](std::uint16_t schema, std::string_view topic) {
    return w.add_channel(schema, topic, "cdr");
  };
  return Channels{channel(row, "/barsim/trajectory"),
                  channel(pose, "/bar/pose"),
                  channel(pose, "/vehicle1/pose"),
                  channel(pose, "/vehicle2/pose"),
                  channel(pose, "/bar/setpoint"),
                  channel(vector, "/bar/error"),
                  channel(tf, "/tf"),
                  channel(markers, "/scene"),
                  channel(log, "/barsim/events"),
                  channel(log, "/rosout")};
}

struct Event {
  Timestamp stamp;
  LogLevel level;
  std::string by, text;
};

/// events.csv: one message per row at its time, "KIND SEQUENCE: LABEL", named after who wrote it (`by`).
std::vector<Event> read_events(const fs::path& path) {
  std::vector<Event> events;
  if (!fs::exists(path)) return events;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> names = csv_fields(line);
  const auto index = [&](std::string_view name) {
    const auto k = std::find(names.begin(), names.end(), name);
    if (k == names.end()) throw std::runtime_error(fmt::format("{}: expected a column '{}'", path.string(), name));
    return static_cast<std::size_t>(k - names.begin());
  };
  const std::size_t time = index("time"), kind = index("kind"), sequence = index("sequence"), label = index("label"),
                    by = index("by");
  for (int number = 2; std::getline(in, line); ++number) {
    const std::vector<std::string> f = csv_fields(line);
    if (f.size() != names.size()) {
      throw std::runtime_error(
          fmt::format("{}:{}: expected {} fields, found {}", path.string(), number, names.size(), f.size()));
    }
    const std::string text = f[sequence].empty() ? fmt::format("{}: {}", f[kind], f[label])
                                                 : fmt::format("{} {}: {}", f[kind], f[sequence], f[label]);
    double t_s = 0.0;
    const auto [end, error] = std::from_chars(f[time].data(), f[time].data() + f[time].size(), t_s);
    if (error != std::errc() || end != f[time].data() + f[time].size()) {
      throw std::runtime_error(
          fmt::format("{}:{}: expected a time in seconds, found '{}'", path.string(), number, f[time]));
    }
    events.push_back(Event{nanoseconds(t_s), event_level(f[kind]), f[by], text});
  }
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) { return a.stamp < b.stamp; });
  return events;
}

/// Every row's messages, and the events among them in time order.
void write_rows(McapWriter& w, const Channels& c, const Scenario& scenario, const TrajectoryTable& table,
                const std::vector<Event>& events) {
  RunScene scene(scenario, table);
  CdrWriter cdr;
  const std::size_t t = table.column("t");
  const auto publish = [&](std::uint16_t channel, Timestamp stamp) {
    w.write_message(channel, stamp, stamp, cdr.bytes());
  };
  auto next_event = events.begin();
  const auto events_until = [&](Timestamp stamp) {
    for (; next_event != events.end() && next_event->stamp <= stamp; ++next_event) {
      encode_log(cdr, next_event->stamp, next_event->level, next_event->by, next_event->text);
      publish(c.events, next_event->stamp);
    }
  };
  for (std::size_t k = 0; k < table.rows(); ++k) {
    const std::span<const double> row = table.row(k);
    const Timestamp stamp = nanoseconds(row[t]);
    events_until(stamp);
    encode_trajectory_row(cdr, stamp, row);
    publish(c.trajectory, stamp);
    const std::array<Transform, 3> frames{Transform{"bar", scene.bar(row)},
                                          Transform{"vehicle1", scene.vehicle(row, 0)},
                                          Transform{"vehicle2", scene.vehicle(row, 1)}};
    for (std::size_t f = 0; f < frames.size(); ++f) {
      encode_pose_stamped(cdr, stamp, "world", frames[f].pose);
      publish(std::array{c.bar, c.vehicle1, c.vehicle2}[f], stamp);
    }
    encode_pose_stamped(cdr, stamp, "world", scene.setpoint(row));
    publish(c.setpoint, stamp);
    encode_vector3_stamped(cdr, stamp, "world", scene.position_error(row));
    publish(c.error, stamp);
    encode_tf_message(cdr, stamp, "world", frames);
    publish(c.tf, stamp);
    encode_marker_array(cdr, stamp, "world", scene.markers(row));
    publish(c.scene, stamp);
  }
  events_until(std::numeric_limits<Timestamp>::max());  // after the last row (a run that stopped early)
}

/// logs/*.log, each line a message named after its file, stamped at the
/// run's start: the lines carry no simulated time.
void write_logs(McapWriter& w, std::uint16_t channel, const fs::path& logs) {
  if (!fs::is_directory(logs)) return;
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::directory_iterator(logs)) {
    if (e.is_regular_file() && e.path().extension() == ".log") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  CdrWriter cdr;
  for (const fs::path& file : files) {
    std::ifstream in(file);
    const std::string name = file.stem().string();
    for (std::string line; std::getline(in, line);) {
      const bool error = line.find("error") != std::string::npos || line.find("failed") != std::string::npos;
      const bool warning = line.find("warning") != std::string::npos;
      encode_log(cdr, 0, error ? LogLevel::kError : warning ? LogLevel::kWarn : LogLevel::kInfo, name, line);
      w.write_message(channel, 0, 0, cdr.bytes());
    }
  }
}

}  // namespace

ExportReport export_run(const fs::path& directory, const fs::path& out, const std::string& library) {
  if (!fs::is_directory(directory)) {
    throw std::runtime_error(
        fmt::format("{}: expected a run directory (from barsim sim or run), found none", directory.string()));
  }
  ExportReport report{out, 0, 0, 0, std::string(compression_name(best_compression())), {}};
  // Everything is read before anything is written: a run directory that
  // cannot be read leaves no file.
  const TrajectoryTable table = TrajectoryTable::read(directory / "trajectory.csv", report.warnings);
  const Scenario scenario = load_scenario(directory / "scenario.toml");
  const std::vector<Event> events = read_events(directory / "events.csv");
  Metadata summary;
  if (fs::exists(directory / "summary.json")) summary["summary.json"] = file_text(directory / "summary.json");
  // Written beside `out` and renamed when whole: a reader never sees half a file.
  const fs::path partial = out.string() + ".partial";
  try {
    McapWriter w(partial, McapWriter::Options{"ros2", library, best_compression()});
    const Channels channels = add_channels(w, table);
    write_logs(w, channels.rosout, directory / "logs");
    write_rows(w, channels, scenario, table, events);
    w.add_metadata("scenario", {{"scenario.toml", file_text(directory / "scenario.toml")}});
    if (!summary.empty()) w.add_metadata("summary", std::move(summary));
    w.close();
    report.messages = w.message_count();
    report.chunks = w.chunk_count();
  } catch (...) {
    std::error_code ignored;
    fs::remove(partial, ignored);
    throw;
  }
  fs::rename(partial, out);
  report.rows = table.rows();
  return report;
}

}  // namespace barsim::mcap
