#pragma once
/// The range checks of the parameter table, as the components' validators call them.
///
/// The table itself (sim/parameters.h: every key with its member, unit, range and
/// documentation) is declared once, at the top of the library, because it names the members
/// of every layer's structs. The sensor, dynamics and control validators check their ranges
/// through this declaration, so that their includes stay within the lower layers; the rows
/// and CheckRanges' definition live in sim/parameters.cc (one library, linked as one).

#include <cstdint>
#include <string_view>

namespace heliotrope::sim {

/// The struct a parameter is a member of, and so which validator checks it.
enum class Group : std::uint8_t {
  kSensor,      ///< sensor::PyramidSensorParams (Scenario::sensor)
  kMount,       ///< sensor::SensorMount (Scenario::sensor_mount)
  kScenario,    ///< sim::Scenario's own members
  kInitial,     ///< InitialSunAngles
  kCouples,     ///< CouplesParams
  kGyro,        ///< dynamics::GyroParams (Scenario::gyro)
  kControl,     ///< control::ControllerParams (Scenario::control)
  kSuccess,     ///< SuccessCriteria (Scenario::success)
  kDispersion,  ///< campaign::DispersionParams
  kCampaign,    ///< CampaignParams
  kOrbit,       ///< environment::OrbitParams (Scenario::orbit)
  kFdir,        ///< fault::FdirParams (Scenario::fdir)
  kAlbedo,      ///< environment::AlbedoParams (Scenario::albedo)
};

/// Checks each member of `group` in `object` against its range (in SI) and throws
/// ParameterError naming `prefix` + the member, its value in SI and what is allowed.
void CheckRanges(Group group, const void* object, std::string_view prefix = "");

}  // namespace heliotrope::sim
