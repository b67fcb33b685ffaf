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
};

}  // namespace

std::span<const Column<sim::TraceRow>> TraceColumns() { return kTraceColumns; }

void AppendTraceRow(const sim::TraceRow& row, std::string* out) {
  AppendCsvRow(TraceColumns(), row, out);
}

}  // namespace heliotrope::io
