#pragma once
/// Every parameter a configuration sets, declared once: its key (as files and --set write
/// it), the member it lands in, its unit in the file and the scale to SI, its allowed range
/// and one line of documentation. The default is the member's initial value in its struct.
///
/// From this table come the default configuration document (`heliotrope config`), the range
/// checks of the library's validators (in SI, naming the member: ValidatePyramidSensorParams,
/// ValidateControllerParams, ValidateGyroParams, campaign::ValidateDispersion,
/// sim::ValidateScenario) and those of the configuration reader (in file units, naming the
/// key), and the mapping from a member to its key. Rules that tie two members together
/// (exit ≤ enter, the step dividing the period, ...) stay in the validators' code.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>

#include "heliotrope/campaign/dispersion.h"
#include "heliotrope/core/parameter_ranges.h"
#include "heliotrope/sim/simulation.h"

namespace heliotrope::sim {

/// The most cases a campaign may have (campaign.cases, campaign --cases).
inline constexpr long kMaxCases = 100000000;

/// Seeds are 0..kMaxSeed (sim.seed, campaign.seed, --seed): TOML's integers are 64-bit signed.
inline constexpr std::int64_t kMaxSeed = std::numeric_limits<std::int64_t>::max();

/// The campaign's own keys.
struct CampaignParams {
  long cases = 10000;          ///< number of cases
  std::uint64_t seed = 1;      ///< case k draws from (seed, k) alone
};

/// Everything a configuration sets. Default-constructed, it is the default configuration.
struct Settings {
  Scenario scenario;
  CouplesParams couples;             ///< the [thrusters] couples (unless thrusters.custom)
  InitialSunAngles initial_sun;      ///< the initial attitude (unless initial.attitude)
  campaign::DispersionParams dispersion;
  CampaignParams campaign;
};


/// The C++ type of the member, and so the TOML type of the key.
enum class Kind : std::uint8_t {
  kNumber,     ///< double
  kInt,        ///< int
  kLong,       ///< long
  kUint64,     ///< std::uint64_t
  kBool,       ///< bool
  kString,     ///< std::string
  kStrings,    ///< std::vector<std::string> (rules on its items in code)
  kVector3,    ///< Eigen::Vector3d, each component in the range
  kDirection,  ///< Eigen::Vector3d, finite and not zero (only its sense matters)
  kMatrix3,    ///< Eigen::Matrix3d, row by row, finite (rules beyond in code)
  kAttitude,   ///< initial.attitude: no member, read into Scenario::q_NB
  kThrusters,  ///< thrusters.custom: no member, read into Scenario::thrusters
  kFaults,     ///< faults: no member, an array of tables read into Scenario::faults
};

/// A unit: how the file writes it, how the library does, and the factor file → SI.
struct Unit {
  std::string_view file;  ///< "deg/s"; "" for a dimensionless number
  std::string_view si;    ///< "rad/s"
  double to_si = 1.0;
};

/// Allowed values in file units: min and max, each closed or open; infinite = no bound.
/// Numbers are always finite. Integers use int_min..int_max.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;
  std::int64_t int_min = 0;
  std::int64_t int_max = 0;
};

struct Parameter {
  std::string_view key;    ///< "sensor.alpha_m_deg"
  std::string_view field;  ///< the member in its group's struct: "alpha_m"
  Group group;
  Kind kind;
  Unit unit;
  Range range;
  std::string_view doc;   ///< what it is (one line; more lines where a note is needed)
  std::string_view rule;  ///< a limit set by other keys, checked in code ("" if none)
  /// The member inside its group's struct (nullptr for kAttitude, kThrusters and kFaults).
  void* (*member)(void* group_object) = nullptr;
};

/// Every parameter, in the order of the default document.
std::span<const Parameter> Parameters();

/// The parameter with this key, or nullptr.
const Parameter* FindKey(std::string_view key);

/// The parameter whose member path in Settings is `path`: its group's prefix and field, e.g.
/// "control.period_s", "success.angle_rad", "step_s" (a Scenario member),
/// "thrusters.min_on_time_s", "dispersion.adc_bits_max"; nullptr if none.
const Parameter* FindPath(std::string_view path);

/// The group's path in Settings as a prefix ("control.", "" for the scenario itself).
std::string_view GroupPrefix(Group group);

/// The group's struct inside `settings`.
void* GroupObject(Settings& settings, Group group);

/// What the range allows, in the file's terms: "0 < alpha_m_deg < 90", "an integer 0..24",
/// "each component -360 <= rate_deg_s <= 360".
std::string AllowedInFile(const Parameter& parameter);

/// The same in SI, naming the member: "0 < alpha_m < 1.5707963267948966".
std::string AllowedInSi(const Parameter& parameter);

/// True when `value` (file units) is finite and in the range.
bool InRange(const Parameter& parameter, double value);


/// The default configuration document: every table and key with its documentation, unit,
/// range and the default of Settings{} in file units.
std::string DefaultDocument();

}  // namespace heliotrope::sim
