#pragma once
/// CSV text of the sensor studies and the orbit's reflected light, with the exact headers the
/// CLI promises.

#include <string>
#include <vector>

#include "heliotrope/study/albedo_orbit.h"
#include "heliotrope/study/characteristic.h"
#include "heliotrope/study/error_map.h"

namespace heliotrope::io {

inline constexpr const char* kCharacteristicHeader = "alpha_deg,k_cos_eps1,i1_minus_i2";
inline constexpr const char* kErrorMapHeader =
    "alpha_deg,max_alpha_err_deg,max_phi_err_deg,max_angle_err_deg,lit_min,lit_max";

/// Header line, then one line per row; numbers in shortest round-trip form.
std::string CharacteristicCsv(const std::vector<study::CharacteristicRow>& rows);
/// Header line, then one line per row; errors in degrees.
std::string ErrorMapCsv(const std::vector<study::ErrorMapRow>& rows);
/// `heliotrope albedo-orbit`'s CSV (docs/albedo.md): t_s, sun_zenith_deg, sun_fraction,
/// lit_visible_fraction, hold_1..hold_4, hold_max, worst (I_max), then err_E_deg and
/// err_E_thr_deg for each of the study's estimators (empty where E gives no Sun).
std::string AlbedoOrbitCsv(const study::AlbedoOrbitStudy& study);

}  // namespace heliotrope::io
