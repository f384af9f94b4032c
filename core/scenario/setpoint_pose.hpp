// The pose of a [[timeline.setpoint]] entry: each of its position, yaw and
// pitch given either absolutely (position, yaw_deg, pitch_deg) or relative
// to the setpoint before it in time (offset, yaw_offset_deg,
// pitch_offset_deg; docs/scenario.md, [[timeline.setpoint]]).
#pragma once

#include <array>
#include <string_view>

#include "core/model/equilibrium.hpp"
#include "core/scenario/toml_reader.hpp"

namespace barsim {

/// A setpoint's pose as its entry gives it.
struct PoseEntry {
  PoseSetpoint given;  ///< p_W, yaw, pitch [m, rad]: the values, or the offsets where relative
  /// Whether position, yaw and pitch (in that order) are relative. A
  /// relative entry (one giving any offset key) keeps the setpoint before
  /// it in what it does not give: a relative part with a zero offset.
  std::array<bool, 3> relative{false, false, false};
};

/// Reads the pose keys of one entry; refuses an absolute and a relative key
/// for the same part, naming the relative one.
PoseEntry read_pose(TomlTable& entry);

/// The entry's pose: its relative parts added to before's, the pose of the
/// setpoint before it in time. The earliest setpoint has none (before is
/// nullptr): a relative entry there is refused, naming its key.
PoseSetpoint resolve_pose(TomlTable& entry, const PoseEntry& pose, const PoseSetpoint* before);

/// The key of the entry that gave the part an absolute key names
/// (position -> offset, ...): where a check of the resolved pose points.
std::string_view given_key(const PoseEntry& pose, std::string_view absolute_key);

}  // namespace barsim
