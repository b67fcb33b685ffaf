#include "heliotrope/io/trace_csv.h"

#include "heliotrope/math/angles.h"

namespace heliotrope::io {
namespace {

using R = sim::TraceRow;
constexpr CellKind kInteger = CellKind::kInteger, kReal = CellKind::kReal, kText = CellKind::kText;

// An estimated angle [deg], nothing when the cycle has no estimate.
Cell Estimated(const R& r, double angle_rad) {
  return r.estimate_valid ? Cell(RadToDeg(angle_rad)) : Cell();
}

// A direction that may be unknown (zero): nothing then.
Cell Known(const Eigen::Vector3d& v, int k) { return v.isZero() ? Cell() : Cell(v[k]); }
Cell KnownAngle(const Eigen::Vector3d& v, double angle_rad) {
  return v.isZero() ? Cell() : Cell(RadToDeg(angle_rad));
}

// "none", or the firing thrusters numbered from 1, joined by '+'.
std::string FiringThrusters(std::uint32_t mask) {
  if (mask == 0) return "none";
  std::string text;
  for (int k = 0; k < 32; ++k) {
    if ((mask >> k & 1U) == 0) continue;
    if (!text.empty()) text += '+';
    text += std::to_string(k + 1);
  }
  return text;
}

// trace.csv's columns, in kTraceHeader's order (a test checks the two agree).
constexpr Column<R> kTraceColumns[] = {
    {"t_s", kReal, [](const R& r) { return Cell(r.t_s); }},
    {"alpha_true_deg", kReal, [](const R& r) { return Cell(RadToDeg(r.alpha_true_rad)); }},
    {"phi_true_deg", kReal, [](const R& r) { return Cell(RadToDeg(r.phi_true_rad)); }},
    {"alpha_est_deg", kReal, [](const R& r) { return Estimated(r, r.alpha_est_rad); }},
    {"phi_est_deg", kReal, [](const R& r) { return Estimated(r, r.phi_est_rad); }},
    {"sun_b_x", kReal, [](const R& r) { return Cell(r.sun_B.x()); }},
    {"sun_b_y", kReal, [](const R& r) { return Cell(r.sun_B.y()); }},
    {"sun_b_z", kReal, [](const R& r) { return Cell(r.sun_B.z()); }},
    {"w_x_deg_s", kReal, [](const R& r) { return Cell(RadToDeg(r.w_B.x())); }},
    {"w_y_deg_s", kReal, [](const R& r) { return Cell(RadToDeg(r.w_B.y())); }},
    {"w_z_deg_s", kReal, [](const R& r) { return Cell(RadToDeg(r.w_B.z())); }},
    {"q_w", kReal, [](const R& r) { return Cell(r.q_NB.w()); }},
    {"q_x", kReal, [](const R& r) { return Cell(r.q_NB.x()); }},
    {"q_y", kReal, [](const R& r) { return Cell(r.q_NB.y()); }},
    {"q_z", kReal, [](const R& r) { return Cell(r.q_NB.z()); }},
    {"mode", kText, [](const R& r) { return Cell(std::string(control::ModeName(r.mode))); }},
    {"lit", kInteger, [](const R& r) { return Cell(static_cast<long>(r.lit)); }},
    {"fuel_kg", kReal, [](const R& r) { return Cell(r.fuel_kg); }},
    {"sun_fraction", kReal, [](const R& r) { return Cell(r.sun_fraction); }},
    {"fdir", kText,
     [](const R& r) {
       return Cell(r.fdir_flags == 0 ? std::string("ok")
                                     : fault::FdirStateText(r.fdir_flags, r.fdir_excluded_face,
                                                            r.fdir_closed, r.fdir_testing));
     }},
    {"albedo_1", kReal, [](const R& r) { return Cell(r.albedo[0]); }},
    {"albedo_2", kReal, [](const R& r) { return Cell(r.albedo[1]); }},
    {"albedo_3", kReal, [](const R& r) { return Cell(r.albedo[2]); }},
    {"albedo_4", kReal, [](const R& r) { return Cell(r.albedo[3]); }},
    {"i_1", kReal, [](const R& r) { return Cell(r.currents[0]); }},
    {"i_2", kReal, [](const R& r) { return Cell(r.currents[1]); }},
    {"i_3", kReal, [](const R& r) { return Cell(r.currents[2]); }},
    {"i_4", kReal, [](const R& r) { return Cell(r.currents[3]); }},
    {"thrusters", kText, [](const R& r) { return Cell(FiringThrusters(r.thrusters_on)); }},
    {"moon_b_x", kReal, [](const R& r) { return Known(r.moon_B, 0); }},
    {"moon_b_y", kReal, [](const R& r) { return Known(r.moon_B, 1); }},
    {"moon_b_z", kReal, [](const R& r) { return Known(r.moon_B, 2); }},
    {"moon_radius_deg", kReal, [](const R& r) { return KnownAngle(r.moon_B, r.moon_radius_rad); }},
    {"earth_b_x", kReal, [](const R& r) { return Known(r.earth_B, 0); }},
    {"earth_b_y", kReal, [](const R& r) { return Known(r.earth_B, 1); }},
    {"earth_b_z", kReal, [](const R& r) { return Known(r.earth_B, 2); }},
    {"earth_radius_deg", kReal,
     [](const R& r) { return KnownAngle(r.earth_B, r.earth_radius_rad); }},
};

}  // namespace

std::span<const Column<sim::TraceRow>> TraceColumns() { return kTraceColumns; }

void AppendTraceRow(const sim::TraceRow& row, std::string* out) {
  AppendCsvRow(TraceColumns(), row, out);
}

}  // namespace heliotrope::io
