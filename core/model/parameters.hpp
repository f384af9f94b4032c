// Physical parameters of the bar-and-two-UAVs system (paper Section III).
// A Model is constructed once from validated parameters and never changes:
// every algorithm takes it by const reference (the MuJoCo model/data split).
#pragma once

#include <array>
#include <string>

namespace barsim {

/// How many vehicles carry the bar. Where code counts vehicles it says
/// kVehicles; where it names one, it says 1 or 2 (an id) or 0 or 1 (an index).
inline constexpr int kVehicles = 2;

/// Which cables are taut (true) or slack (false), by vehicle index.
using CableModes = std::array<bool, kVehicles>;
inline constexpr CableModes kBothTaut{true, true};

/// One vehicle and its cable. Vehicle j of the paper has id j (1 or 2).
struct VehicleParameters {
  int id = 0;
  double mass = 0.0;          ///< m_j [kg]
  double cable_length = 0.0;  ///< l_j [m]
  double attachment = 0.0;    ///< d_j [m], > 0 when the attachment point lies along +n
  bool operator==(const VehicleParameters&) const = default;
};

struct BarParameters {
  double mass = 0.0;     ///< m [kg]
  double inertia = 0.0;  ///< J [kg m^2], about the centre of mass, orthogonal to the bar
  bool operator==(const BarParameters&) const = default;
};

struct ModelParameters {
  double g = 9.81;  ///< gravity [m/s^2], acting along -e3
  BarParameters bar;
  std::array<VehicleParameters, kVehicles> vehicle;
  bool operator==(const ModelParameters&) const = default;
};

/// Validated, immutable model. Vehicle index 0 is vehicle id 1, index 1 is id 2.
class Model {
 public:
  /// Throws std::invalid_argument naming the bad value and what was expected.
  explicit Model(const ModelParameters& parameters);

  double g() const { return p_.g; }
  double m() const { return p_.bar.mass; }
  double J() const { return p_.bar.inertia; }
  double m_vehicle(int i) const { return p_.vehicle[i].mass; }
  double l(int i) const { return p_.vehicle[i].cable_length; }
  double d(int i) const { return p_.vehicle[i].attachment; }
  const ModelParameters& parameters() const { return p_; }

  /// Index (0 or 1) of the vehicle with paper id 1 or 2; throws otherwise.
  static int index_of_id(int id);

 private:
  ModelParameters p_;
};

}  // namespace barsim
