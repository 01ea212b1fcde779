/* kc_metrics.h: K&C report metrics of a wheel-travel run, each a KPI with its unit, each a
 * least-squares slope over the recorded points (x forward, z up, ISO 8855):
 *   opposite travel, with tyres:
 *     roll_centre_height_kinematic_mm  h = d(mean lateral patch motion)/d(roll angle, rad),
 *                                      above the ground (the patches' design height): rolling
 *                                      by phi about a point h above the ground moves a ground
 *                                      point sideways by h phi
 *   parallel travel:
 *     ride_rate_N_per_mm (tyres)       d(mean pad force)/d(pad travel): the wheel rate in
 *                                      series with the tyre
 *     ride_rate_series_N_per_mm        1 / (1 / k_wheel + 1 / k_tyre), k_wheel the fitted
 *                                      d(mean pad force)/d(mean wheel-centre z): its check
 *     wheel_recession_mm_per_mm        -d(mean wheel-centre x)/d(mean wheel-centre z):
 *                                      rearward motion per bump; also tan of the wheel
 *                                      centre's side-view swing-arm angle
 *   parallel travel, with a vehicle: block:
 *     anti_squat_pct                   100 tan(theta_centre) wheelbase / cg_height (traction at
 *                                      the wheel centre)
 *     anti_lift_pct (tyres)            100 rear_brake_share tan(theta_patch) wheelbase /
 *                                      cg_height, theta_patch from -dx/dz of the contact patch
 *                                      on the knuckle (outboard brakes: the braked wheel moves
 *                                      with the knuckle) */
#ifndef CTBARIG_SCENARIO_KC_METRICS_H
#define CTBARIG_SCENARIO_KC_METRICS_H

#include "channels/channels.h"
#include "model/model.h"

void kc_metrics(const Model *m, const Channels *ch, KpiSet *kpi);

/* The compliance metrics from the 12 x 12 wheel-centre compliance C (scenario.h; rows x, y, z,
 * rx, ry, rz of the left then the right centre; columns fx .. mz likewise; SI), for the left
 * wheel, with both wheels loaded alike (in phase) unless named otherwise, and as a K&C machine
 * measures them: the pads holding their height (C condensed on the wheel centres' z, reacted
 * through the pad-to-centre compliance: a tyre's vertical one, or none);
 * loads at the contact patch (a tyre's radius R below the centre: the force plus its moment
 * about the centre) where a K&C machine applies them:
 *   lateral_force_steer_deg_per_kN, lateral_force_camber_deg_per_kN   lateral force at the patches
 *   lateral_force_steer_opposite_deg_per_kN                           left +y, right -y
 *   roll_centre_height_force_compliance_mm  (tyres) the force-based roll centre of the lateral
 *                                        test: h = -(R_L - R_R) T / (2 sum F_y), R the pads' forces
 *                                        (static_load.c's roll_centre_height_force_mm, README)
 *   single_wheel_rate_compliance_N_per_mm, single_wheel_coupling_compliance_N_per_mm
 *                                        P = (C_zz + s I)^-1, Z = C_zz P: P00 / Z00 and P10 / Z00
 *                                        (the left pad moves, the right holds)
 *   ride_rate_compliance_N_per_mm        (tyres) (P00 + P01 + P10 + P11) / 2
 *   roll_centre_height_kinematic_compliance_mm  (tyres) h_force x pad roll / centre roll
 *                                        (opposite pad travel, from Z): reciprocity
 *   lateral_stiffness_N_per_mm           the left patch's lateral motion (the wheel's, plus R
 *                                        times its roll; a tyre's own lateral compliance is not
 *                                        in C and not included)
 *   longitudinal_compliance_mm_per_kN    the wheel centre's x per kN of a force at the centre
 *   longitudinal_compliance_free_z_mm_per_kN   the same with the pads free in z (C itself)
 *   braking_force_steer_deg_per_kN       a rearward force at the patches (outboard brakes)
 *   traction_force_steer_deg_per_kN      a forward force at the wheel centres
 *   aligning_torque_steer_deg_per_kNm    a moment about z at each wheel (+z: steering left)
 * Toe is positive toe-in (left: -rz, right: +rz), camber positive top outward (left: -rx). */
void kc_compliance_metrics(const Model *m, const double C[12][12], KpiSet *kpi);

#endif
