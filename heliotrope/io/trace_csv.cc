#include "heliotrope/io/trace_csv.h"

#include <fmt/format.h>

#include <iterator>

#include "heliotrope/math/angles.h"

namespace heliotrope::io {

void AppendTraceRow(const sim::TraceRow& r, std::string* out) {
  auto it = std::back_inserter(*out);
  fmt::format_to(it, "{},{},{},", r.t_s, RadToDeg(r.alpha_true_rad), RadToDeg(r.phi_true_rad));
  if (r.estimate_valid) {
    fmt::format_to(it, "{},{},", RadToDeg(r.alpha_est_rad), RadToDeg(r.phi_est_rad));
  } else {
    fmt::format_to(it, ",,");
  }
  fmt::format_to(it, "{},{},{},{},{},{},{},{},{},{},{},{},{},{},", r.sun_B.x(), r.sun_B.y(),
                 r.sun_B.z(), RadToDeg(r.w_B.x()), RadToDeg(r.w_B.y()), RadToDeg(r.w_B.z()),
                 r.q_NB.w(), r.q_NB.x(), r.q_NB.y(), r.q_NB.z(), control::ModeName(r.mode), r.lit,
                 r.fuel_kg, r.sun_fraction);
  if (r.fdir_flags == 0) {
    out->append("ok");
  } else {
    out->append(fault::FdirStateText(r.fdir_flags, r.fdir_excluded_face, r.fdir_closed,
                                     r.fdir_testing));
  }
  fmt::format_to(it, ",{},{},{},{}\n", r.albedo[0], r.albedo[1], r.albedo[2], r.albedo[3]);
}

}  // namespace heliotrope::io
