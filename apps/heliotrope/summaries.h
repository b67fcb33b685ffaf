#pragma once
// The plain-text summaries of the two studies, shared by their commands and `studies`.

#include <string>

#include "heliotrope/sensor/pyramid_sensor.h"
#include "heliotrope/study/characteristic.h"
#include "heliotrope/study/error_map.h"

namespace heliotrope::cli {

std::string CharacteristicSummaryText(const sensor::PyramidSensor& sensor,
                                      const study::CharacteristicSummary& summary);

std::string ErrorMapSummaryText(const sensor::PyramidSensor& sensor,
                                const study::ErrorMapSummary& summary);

}  // namespace heliotrope::cli
