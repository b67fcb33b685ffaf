#pragma once
/// The trace of one simulated run, as CSV: one row per control cycle.

#include <span>
#include <string>

#include "heliotrope/io/table.h"
#include "heliotrope/sim/simulation.h"

namespace heliotrope::io {

/// sun_b: the true Sun in B; w: true body rate in B; q: q_NB scalar first; α_est and φ_est
/// are empty when no estimate exists; fuel_kg is cumulative; sun_fraction is the visible
/// fraction of the solar disc (1 without an environment); fdir is the fault management's
/// state, "ok" or its findings joined by '+' (fault::FdirStateText: "cell2_excluded",
/// "valve_test5", "thruster5_closed", "group_degraded", "gyro_replaced", ...); albedo_1..4 are
/// the currents of reflected sunlight in what cells 1..4 read [I_max] (docs/albedo.md);
/// i_1..4 what the cells read [I_max]; thrusters the thrusters that fire in the cycle,
/// numbered from 1 and joined by '+' ("3+9"), or "none"; moon_b and earth_b the bodies'
/// directions in B and moon_radius_deg, earth_radius_deg their discs' angular radii, empty
/// without an orbit (docs/control.md, "The trace").
inline constexpr const char* kTraceHeader =
    "t_s,alpha_true_deg,phi_true_deg,alpha_est_deg,phi_est_deg,sun_b_x,sun_b_y,sun_b_z,"
    "w_x_deg_s,w_y_deg_s,w_z_deg_s,q_w,q_x,q_y,q_z,mode,lit,fuel_kg,sun_fraction,fdir,"
    "albedo_1,albedo_2,albedo_3,albedo_4,i_1,i_2,i_3,i_4,thrusters,moon_b_x,moon_b_y,moon_b_z,"
    "moon_radius_deg,earth_b_x,earth_b_y,earth_b_z,earth_radius_deg";

/// trace.csv's columns (kTraceHeader's names): what each holds and how a row gives it.
std::span<const Column<sim::TraceRow>> TraceColumns();

/// Appends one row (numbers in shortest round-trip form) and a newline.
void AppendTraceRow(const sim::TraceRow& row, std::string* out);

}  // namespace heliotrope::io
