// The ROS 2 messages of a run's MCAP file, as CDR (cdr_writer.hpp), and
// their ros2msg schemas: the message's own definition, then each type it
// uses in a section "MSG: pkg/Type" after a line of 80 '=' (the form
// rosbag2 writes and Foxglove, PlotJuggler and @foxglove/rosmsg read). The
// layouts are ROS 2 Humble's and later (Marker with its texture and
// mesh_file fields), so `ros2 bag play` publishes them as they are. No
// equation.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tools/mcap/cdr_writer.hpp"
#include "tools/mcap/mcap_writer.hpp"

namespace barsim::mcap {

struct Pose {
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();  ///< [m], in the frame of the header
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

struct Color {
  float r = 1.0F, g = 1.0F, b = 1.0F, a = 1.0F;
};

/// visualization_msgs/msg/Marker's type constants used here.
enum class MarkerType : std::int32_t { kArrow = 0, kCube = 1, kCylinder = 3, kLineStrip = 4 };

struct Marker {
  std::string_view ns;
  std::int32_t id = 0;
  MarkerType type = MarkerType::kCube;
  Pose pose;
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();  ///< [m]; a line's width in x; an arrow's shaft, head, head length
  Color color;
  std::span<const Eigen::Vector3d> points;  ///< a line strip's or an arrow's points [m], in the marker's frame
};

struct Transform {
  std::string_view child_frame_id;
  Pose pose;  ///< of the child in the parent frame
};

/// rcl_interfaces/msg/Log's levels.
enum class LogLevel : std::uint8_t { kDebug = 10, kInfo = 20, kWarn = 30, kError = 40, kFatal = 50 };

/// The schemas, by full name (e.g. "geometry_msgs/msg/PoseStamped").
std::string pose_stamped_schema();
std::string vector3_stamped_schema();
std::string tf_message_schema();
std::string marker_array_schema();
std::string log_schema();
/// barsim_msgs/msg/TrajectoryRow: a stamp and one float64 per column,
/// named as the column in lower case; throws std::invalid_argument for a
/// column whose lower-case name is no ROS 2 field name.
std::string trajectory_row_schema(std::span<const std::string> columns);
/// The field name of a column: the column's name in lower case.
std::string trajectory_field_name(std::string_view column);

/// Each message as CDR into out (begun anew), stamped `stamp` [ns since the run's start].
void encode_pose_stamped(CdrWriter& out, Timestamp stamp, std::string_view frame_id, const Pose& pose);
void encode_vector3_stamped(CdrWriter& out, Timestamp stamp, std::string_view frame_id, const Eigen::Vector3d& v);
void encode_tf_message(CdrWriter& out, Timestamp stamp, std::string_view parent_frame_id,
                       std::span<const Transform> transforms);
void encode_marker_array(CdrWriter& out, Timestamp stamp, std::string_view frame_id, std::span<const Marker> markers);
void encode_log(CdrWriter& out, Timestamp stamp, LogLevel level, std::string_view name, std::string_view text);
void encode_trajectory_row(CdrWriter& out, Timestamp stamp, std::span<const double> row);

}  // namespace barsim::mcap
