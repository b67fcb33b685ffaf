#include "heliotrope/io/run_json.h"

#include "heliotrope/fault/fdir.h"
#include "heliotrope/math/angles.h"

namespace heliotrope::io {
namespace {

// One object per injected fault: what it was and what the FDIR made of it.
Json FaultsJson(const sim::Scenario& s, const sim::RunResult& r) {
  Json out = Json::array();
  for (const fault::FaultDetection& d : fault::MatchDetections(s.faults, r.fdir_events)) {
    out.push_back({{"component", fault::ComponentName(d.fault.component)},
                   {"index", d.fault.index},
                   {"kind", fault::KindName(d.fault.kind)},
                   {"start_s", d.fault.start_s},
                   {"detected_s", d.detected ? Json(d.detected_s) : Json(nullptr)},
                   {"isolated", d.isolated}});
  }
  return out;
}

// What the FDIR decided: one object per decision, whether or not a fault was injected.
Json DetectionsJson(const sim::RunResult& r) {
  Json out = Json::array();
  for (const fault::FdirEvent& e : r.fdir_events) {
    out.push_back({{"component", fault::ComponentName(e.component)},
                   {"index", e.index == 0 ? Json(nullptr) : Json(e.index)},
                   {"detected_s", e.detected_s},
                   {"isolated", e.isolated}});
  }
  return out;
}

}  // namespace

Json RunSummaryJson(const sim::Scenario& s, const sim::RunResult& r) {
  return {{"success", r.success},
          {"acquisition_time_s", ValueOrNull(r.acquisition_time_s)},
          {"fuel_kg", r.fuel_kg},
          {"pulses", r.pulses},
          {"max_alpha_err_deg", RadToDeg(r.max_alpha_err_rad)},
          {"max_phi_err_deg", RadToDeg(r.max_phi_err_rad)},
          {"max_angle_err_deg", RadToDeg(r.max_angle_err_rad)},
          {"max_angle_err_after_10s_deg", RadToDeg(r.max_angle_err_after_10s_rad)},
          {"final_pointing_err_deg", RadToDeg(r.final_pointing_err_rad)},
          {"final_rate_deg_s", RadToDeg(r.final_rate_rad_s)},
          {"sim_time_s", r.sim_time_s},
          {"inconsistent_readings", r.inconsistent_readings},
          {"failure", r.failure.empty() ? Json(nullptr) : Json(r.failure)},
          {"eclipse_s", r.eclipse_s},
          {"sun_first_visible_s", ValueOrNull(r.sun_first_visible_s)},
          {"max_reacquisition_after_eclipse_s", ValueOrNull(r.max_reacquisition_after_eclipse_s)},
          {"max_albedo_current", r.max_albedo_current},
          {"faults", FaultsJson(s, r)},
          {"detections", DetectionsJson(r)}};
}

}  // namespace heliotrope::io
