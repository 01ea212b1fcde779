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

#endif
