#pragma once
// The replay page's parts, built into the program (apps/heliotrope/replay/embed.cmake): the
// page's template, its script, and Debian's three.js (libjs-three) with its orbit controls.

#include <string_view>

namespace heliotrope::cli::replay_assets {

extern const std::string_view kPage;      ///< replay/replay.html, with {{...}} to fill in
extern const std::string_view kApp;       ///< replay/replay.js
extern const std::string_view kThree;     ///< three.min.js
extern const std::string_view kControls;  ///< examples/js/controls/OrbitControls.js

}  // namespace heliotrope::cli::replay_assets
