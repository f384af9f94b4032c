// The definitions of ROS 2's std_msgs, geometry_msgs, tf2_msgs,
// visualization_msgs, sensor_msgs, builtin_interfaces and rcl_interfaces
// messages that a run's file uses, and their CDR. No equation.

#include "tools/mcap/ros_messages.hpp"

#include <fmt/format.h>

#include <cctype>
#include <stdexcept>

namespace barsim::mcap {
namespace {

constexpr std::string_view kSeparatorText =
    "================================================================================\n";

constexpr std::string_view kTimeText = "int32 sec\nuint32 nanosec\n";
constexpr std::string_view kDurationText = "int32 sec\nuint32 nanosec\n";
constexpr std::string_view kHeaderText = "builtin_interfaces/Time stamp\nstring frame_id\n";
constexpr std::string_view kPointText = "float64 x\nfloat64 y\nfloat64 z\n";
constexpr std::string_view kVector3Text = "float64 x\nfloat64 y\nfloat64 z\n";
constexpr std::string_view kQuaternionText = "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n";
constexpr std::string_view kPoseText = "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n";
constexpr std::string_view kColorText = "float32 r\nfloat32 g\nfloat32 b\nfloat32 a\n";

/// The message's definition, then each dependency's section.
std::string schema(std::string_view definition,
                   std::initializer_list<std::pair<std::string_view, std::string_view>> dependencies) {
  std::string out(definition);
  for (const auto& [name, text] : dependencies) out += fmt::format("{}MSG: {}\n{}", kSeparatorText, name, text);
  return out;
}

void time(CdrWriter& out, Timestamp stamp) {
  out.i32(static_cast<std::int32_t>(stamp / 1'000'000'000));
  out.u32(static_cast<std::uint32_t>(stamp % 1'000'000'000));
}

void header(CdrWriter& out, Timestamp stamp, std::string_view frame_id) {
  time(out, stamp);
  out.string(frame_id);
}

void vector3(CdrWriter& out, const Eigen::Vector3d& v) {
  out.f64(v.x());
  out.f64(v.y());
  out.f64(v.z());
}

void quaternion(CdrWriter& out, const Eigen::Quaterniond& q) {
  out.f64(q.x());
  out.f64(q.y());
  out.f64(q.z());
  out.f64(q.w());
}

void pose(CdrWriter& out, const Pose& p) {
  vector3(out, p.position_W);
  quaternion(out, p.orientation);
}

void marker(CdrWriter& out, Timestamp stamp, std::string_view frame_id, const Marker& m) {
  header(out, stamp, frame_id);
  out.string(m.ns);
  out.i32(m.id);
  out.i32(static_cast<std::int32_t>(m.type));
  out.i32(0);  // action ADD
  pose(out, m.pose);
  vector3(out, m.scale);
  for (const float c : {m.color.r, m.color.g, m.color.b, m.color.a}) out.f32(c);
  out.i32(0);  // lifetime 0: until replaced
  out.u32(0);
  out.boolean(false);  // frame_locked
  out.sequence(m.points.size());
  for (const Eigen::Vector3d& p : m.points) vector3(out, p);
  out.sequence(0);     // colors: all of m.color
  out.string("");      // texture_resource
  header(out, 0, "");  // texture: an empty sensor_msgs/CompressedImage
  out.string("");
  out.sequence(0);
  out.sequence(0);  // uv_coordinates
  out.string("");   // text
  out.string("");   // mesh_resource
  out.string("");   // mesh_file: filename, data
  out.sequence(0);
  out.boolean(false);  // mesh_use_embedded_materials
}

}  // namespace

std::string pose_stamped_schema() {
  return schema("std_msgs/Header header\ngeometry_msgs/Pose pose\n", {{"std_msgs/Header", kHeaderText},
                                                                      {"builtin_interfaces/Time", kTimeText},
                                                                      {"geometry_msgs/Pose", kPoseText},
                                                                      {"geometry_msgs/Point", kPointText},
                                                                      {"geometry_msgs/Quaternion", kQuaternionText}});
}

std::string vector3_stamped_schema() {
  return schema("std_msgs/Header header\ngeometry_msgs/Vector3 vector\n", {{"std_msgs/Header", kHeaderText},
                                                                           {"builtin_interfaces/Time", kTimeText},
                                                                           {"geometry_msgs/Vector3", kVector3Text}});
}

std::string tf_message_schema() {
  return schema("geometry_msgs/TransformStamped[] transforms\n",
                {{"geometry_msgs/TransformStamped",
                  "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform\n"},
                 {"std_msgs/Header", kHeaderText},
                 {"builtin_interfaces/Time", kTimeText},
                 {"geometry_msgs/Transform", "geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n"},
                 {"geometry_msgs/Vector3", kVector3Text},
                 {"geometry_msgs/Quaternion", kQuaternionText}});
}

std::string marker_array_schema() {
  constexpr std::string_view kMarkerText =
      "int32 ARROW=0\nint32 CUBE=1\nint32 SPHERE=2\nint32 CYLINDER=3\nint32 LINE_STRIP=4\nint32 LINE_LIST=5\n"
      "int32 CUBE_LIST=6\nint32 SPHERE_LIST=7\nint32 POINTS=8\nint32 TEXT_VIEW_FACING=9\nint32 MESH_RESOURCE=10\n"
      "int32 TRIANGLE_LIST=11\nint32 ADD=0\nint32 MODIFY=0\nint32 DELETE=2\nint32 DELETEALL=3\n"
      "std_msgs/Header header\nstring ns\nint32 id\nint32 type\nint32 action\ngeometry_msgs/Pose pose\n"
      "geometry_msgs/Vector3 scale\nstd_msgs/ColorRGBA color\nbuiltin_interfaces/Duration lifetime\n"
      "bool frame_locked\ngeometry_msgs/Point[] points\nstd_msgs/ColorRGBA[] colors\nstring texture_resource\n"
      "sensor_msgs/CompressedImage texture\nvisualization_msgs/UVCoordinate[] uv_coordinates\nstring text\n"
      "string mesh_resource\nvisualization_msgs/MeshFile mesh_file\nbool mesh_use_embedded_materials\n";
  return schema("visualization_msgs/Marker[] markers\n",
                {{"visualization_msgs/Marker", kMarkerText},
                 {"std_msgs/Header", kHeaderText},
                 {"builtin_interfaces/Time", kTimeText},
                 {"geometry_msgs/Pose", kPoseText},
                 {"geometry_msgs/Point", kPointText},
                 {"geometry_msgs/Quaternion", kQuaternionText},
                 {"geometry_msgs/Vector3", kVector3Text},
                 {"std_msgs/ColorRGBA", kColorText},
                 {"builtin_interfaces/Duration", kDurationText},
                 {"sensor_msgs/CompressedImage", "std_msgs/Header header\nstring format\nuint8[] data\n"},
                 {"visualization_msgs/UVCoordinate", "float32 u\nfloat32 v\n"},
                 {"visualization_msgs/MeshFile", "string filename\nuint8[] data\n"}});
}

std::string log_schema() {
  return schema(
      "uint8 DEBUG=10\nuint8 INFO=20\nuint8 WARN=30\nuint8 ERROR=40\nuint8 FATAL=50\n"
      "builtin_interfaces/Time stamp\nuint8 level\nstring name\nstring msg\nstring file\nstring function\n"
      "uint32 line\n",
      {{"builtin_interfaces/Time", kTimeText}});
}

std::string trajectory_field_name(std::string_view column) {
  std::string name;
  for (const char c : column) name.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  const bool valid = !name.empty() && std::islower(static_cast<unsigned char>(name[0])) != 0 &&
                     name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") == std::string::npos &&
                     !name.ends_with('_') && name.find("__") == std::string::npos;
  if (!valid) {
    throw std::invalid_argument(fmt::format(
        "trajectory.csv column '{}': expected a name that is a ROS 2 field name in lower case (a letter, then "
        "letters, digits and single underscores)",
        column));
  }
  return name;
}

std::string trajectory_row_schema(std::span<const std::string> columns) {
  std::string definition =
      "# One row of barsim's trajectory.csv (docs/runtime.md): each column as a float64 of its name in lower case.\n"
      "builtin_interfaces/Time stamp\n";
  for (const std::string& c : columns) definition += fmt::format("float64 {}\n", trajectory_field_name(c));
  return schema(definition, {{"builtin_interfaces/Time", kTimeText}});
}

void encode_pose_stamped(CdrWriter& out, Timestamp stamp, std::string_view frame_id, const Pose& p) {
  out.begin();
  header(out, stamp, frame_id);
  pose(out, p);
}

void encode_vector3_stamped(CdrWriter& out, Timestamp stamp, std::string_view frame_id, const Eigen::Vector3d& v) {
  out.begin();
  header(out, stamp, frame_id);
  vector3(out, v);
}

void encode_tf_message(CdrWriter& out, Timestamp stamp, std::string_view parent_frame_id,
                       std::span<const Transform> transforms) {
  out.begin();
  out.sequence(transforms.size());
  for (const Transform& t : transforms) {
    header(out, stamp, parent_frame_id);
    out.string(t.child_frame_id);
    pose(out, t.pose);  // translation, rotation: the layout of a pose
  }
}

void encode_marker_array(CdrWriter& out, Timestamp stamp, std::string_view frame_id, std::span<const Marker> markers) {
  out.begin();
  out.sequence(markers.size());
  for (const Marker& m : markers) marker(out, stamp, frame_id, m);
}

void encode_log(CdrWriter& out, Timestamp stamp, LogLevel level, std::string_view name, std::string_view text) {
  out.begin();
  time(out, stamp);
  out.u8(static_cast<std::uint8_t>(level));
  out.string(name);
  out.string(text);
  out.string("");  // file
  out.string("");  // function
  out.u32(0);      // line
}

void encode_trajectory_row(CdrWriter& out, Timestamp stamp, std::span<const double> row) {
  out.begin();
  time(out, stamp);
  for (const double v : row) out.f64(v);
}

}  // namespace barsim::mcap
