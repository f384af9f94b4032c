// Reads a [[timeline.setpoint]]'s pose, absolute or relative to the one before
// it: no equation.

#include "core/scenario/setpoint_pose.hpp"

#include <fmt/format.h>

#include "core/model/units.hpp"

namespace barsim {
namespace {

/// The absolute and relative key of each part of the pose, in PoseEntry::relative's order.
struct PoseKeys {
  std::string_view absolute, relative;
};
constexpr std::array<PoseKeys, 3> kPoseKeys{
    {{"position", "offset"}, {"yaw_deg", "yaw_offset_deg"}, {"pitch_deg", "pitch_offset_deg"}}};

}  // namespace

PoseEntry read_pose(TomlTable& entry) {
  PoseEntry pose;
  bool any_relative = false;
  for (const PoseKeys& k : kPoseKeys) {
    entry.accept(k.relative);
    if (entry.has(k.absolute) && entry.has(k.relative)) {
      entry.fail(k.relative, fmt::format("conflicts with {}: give {} (absolute) or {} (relative to the setpoint "
                                         "before), not both",
                                         k.absolute, k.absolute, k.relative));
    }
    any_relative = any_relative || entry.has(k.relative);
  }
  // In a relative entry, a part that no key gives is kept: relative, offset 0.
  for (size_t k = 0; k < kPoseKeys.size(); ++k) {
    pose.relative[k] = entry.has(kPoseKeys[k].relative) || (any_relative && !entry.has(kPoseKeys[k].absolute));
  }
  const auto key = [&](size_t k) { return pose.relative[k] ? kPoseKeys[k].relative : kPoseKeys[k].absolute; };
  PoseSetpoint& p = pose.given;
  p.p_W = entry.vector3(key(0), pose.relative[0] ? std::optional<Vector3>(Vector3::Zero()) : std::nullopt);
  p.yaw = entry.number(key(1), 0.0, NumberRange::any()) * kRadiansPerDegree;
  p.pitch = entry.number(key(2), 0.0, NumberRange::any()) * kRadiansPerDegree;
  for (size_t k = 0; k < kPoseKeys.size(); ++k) entry.accept(kPoseKeys[k].absolute);
  return pose;
}

PoseSetpoint resolve_pose(TomlTable& entry, const PoseEntry& pose, const PoseSetpoint* before) {
  PoseSetpoint p = pose.given;
  if (before == nullptr) {
    for (size_t k = 0; k < kPoseKeys.size(); ++k) {
      if (!pose.relative[k] || !entry.has(kPoseKeys[k].relative)) continue;
      entry.fail(kPoseKeys[k].relative,
                 fmt::format("the earliest setpoint has no setpoint before it to be relative to: give {}",
                             kPoseKeys[k].absolute));
    }
    return p;
  }
  if (pose.relative[0]) p.p_W += before->p_W;
  if (pose.relative[1]) p.yaw += before->yaw;
  if (pose.relative[2]) p.pitch += before->pitch;
  return p;
}

std::string_view given_key(const PoseEntry& pose, std::string_view absolute_key) {
  for (size_t k = 0; k < kPoseKeys.size(); ++k) {
    if (kPoseKeys[k].absolute == absolute_key && pose.relative[k]) return kPoseKeys[k].relative;
  }
  return absolute_key;
}

}  // namespace barsim
