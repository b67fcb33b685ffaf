#pragma once
// The plain-text summaries of the two studies, shared by their commands and `studies`, and
// of one run, shared by `simulate` and `plant`.

#include <string>
#include <vector>

#include "heliotrope/io/config.h"
#include "heliotrope/sensor/pyramid_sensor.h"
#include "heliotrope/sim/simulation.h"
#include "heliotrope/study/characteristic.h"
#include "heliotrope/study/error_map.h"
#include "heliotrope/study/paper_readings.h"

namespace heliotrope::cli {

std::string CharacteristicSummaryText(const sensor::PyramidSensor& sensor,
                                      const study::CharacteristicSummary& summary);

std::string ErrorMapSummaryText(const sensor::PyramidSensor& sensor,
                                const study::ErrorMapSummary& summary);

/// The readings of the paper's text beside the paper's own figures: one row per reading
/// (exact up to, the band peaks in α and φ, the largest errors above the band, where the
/// whole map peaks, whether both peaks lie in the band), in degrees, then the paper's row.
/// `alpha_m_deg` is the sensor's α_M, which places the band.
std::string ReadingsText(const std::vector<study::ReadingResult>& readings, double alpha_m_deg);

/// Prints the run in words: the outcome, fuel, errors, the fault management's decisions and
/// the first mode changes.
void PrintRun(const io::Config& config, const sim::RunResult& result, double wall_s);

}  // namespace heliotrope::cli
