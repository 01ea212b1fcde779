/* summary.json, written with jansson: the record of a run that compare and CI read back. */
#include <errno.h>
#include <string.h>
#include <jansson.h>
#include <math.h>

#include "output/output.h"

static json_t *number(double v) { return isfinite(v) ? json_real(v) : json_null(); }

static json_t *solver_json(const Model *m, const RunInfo *info) {
  json_t *s = json_object();
  const int expl = m->test.solver == SOLVER_EXPLICIT;
  json_object_set_new(s, "method", json_string(expl ? "explicit" : "implicit"));
  json_object_set_new(s, "equilibria", json_string(m->test.static_solver ? "static: Newton's method, analytic tangent"
                                                                         : "dynamic: settling in time"));
  json_object_set_new(s, "step_s", json_real(m->test.step));
  json_object_set_new(s, "rows_per_step", json_integer(info->rows));
  json_object_set_new(s, "coordinates", json_integer(info->coordinates));
  json_object_set_new(s, "half_bandwidth", json_integer(info->bandwidth));
  json_object_set_new(s, "bodies", json_integer(m->nbody));
  json_object_set_new(s, "beam_elements", json_integer(m->nelem));
  json_object_set_new(s, "force_elements", json_integer(m->nforce));
  json_object_set_new(s, "linear_solver",
                      json_string(expl ? "none (forces applied with addBaseForce)"
                                       : "implicit rows in the multibodies' coordinates: LAPACK band Cholesky "
                                         "(dpbsv) of M + h J^T diag(h k + c) J; row forces to Bullet as link loads"));
  json_object_set_new(s, "engine", json_string("Bullet Featherstone btMultiBody, double precision"));
  return s;
}

static json_t *settle_json(const Model *m, const RunInfo *info) {
  json_t *s = json_object();
  const ScenarioResult *r = info->result;
  json_object_set_new(s, "settled", json_boolean(r && r->settled));
  json_object_set_new(s, "time_s", r && r->settled ? json_real(r->settle_time) : json_null());
  json_object_set_new(s, "velocity_residual_mm_s", number(r ? r->velocity_residual * 1e3 : NAN));
  json_object_set_new(s, "angular_velocity_residual_deg_s", number(r ? r->angular_residual * 180.0 / M_PI : NAN));
  json_object_set_new(s, "force_residual", number(r ? r->force_residual : NAN));
  json_object_set_new(s, "velocity_tolerance_mm_s", json_real(m->test.settle_velocity * 1e3));
  json_object_set_new(s, "angular_velocity_tolerance_deg_s", json_real(m->test.settle_angular * 180.0 / M_PI));
  json_object_set_new(s, "force_tolerance", json_real(m->test.settle_force));
  json_object_set_new(s, "steps_required", json_integer(m->test.settle_steps));
  json_t *pts = json_array(); /* every equilibrium point: how it was found and its residual */
  for (int i = 0; r && i < r->npoint; i++) {
    const SimPoint *p = &r->point[i];
    json_t *o = json_object();
    if (m->test.type == TEST_WHEEL_TRAVEL) json_object_set_new(o, "travel_input_mm", number(p->input * 1e3));
    else json_object_set_new(o, "load_factor", number(p->input));
    json_object_set_new(o, "method", json_string(p->method == SIM_POINT_STATIC ? "static" : "dynamic"));
    json_object_set_new(o, "settled", json_boolean(p->settled));
    json_object_set_new(o, "steps", json_integer(p->steps));
    if (p->method == SIM_POINT_STATIC || p->fallback) { /* Newton's, or its attempt before the dynamic fallback */
      json_object_set_new(o, "iterations", json_integer(p->iterations));
      json_object_set_new(o, "correction", number(p->correction));
    }
    if (p->fallback) json_object_set_new(o, "fallback", json_string("the static solver did not converge: settled dynamically"));
    json_object_set_new(o, "force_residual", number(p->force_residual));
    json_array_append_new(pts, o);
  }
  json_object_set_new(s, "points", pts);
  return s;
}

/* The wheel-centre compliance, in file units: rows x, y, z (mm) and rx, ry, rz (deg) of the
 * left then the right centre; columns Fx, Fy, Fz (N) and Mx, My, Mz (N m) at them. */
static json_t *compliance_json(const ScenarioResult *r) {
  json_t *c = json_object(), *rows = json_array();
  for (int i = 0; i < 12; i++) {
    json_t *row = json_array();
    for (int j = 0; j < 12; j++) {
      const double to = (i % 6) < 3 ? 1e3 : 180.0 / M_PI; /* m -> mm, rad -> deg */
      json_array_append_new(row, number(r->compliance[i][j] * to));
    }
    json_array_append_new(rows, row);
  }
  json_object_set_new(c, "rows", json_string("x, y, z [mm], rx, ry, rz [deg] of the left, then the right wheel centre"));
  json_object_set_new(c, "columns", json_string("Fx, Fy, Fz [N], Mx, My, Mz [N m] at the left, then the right wheel centre"));
  json_object_set_new(c, "axes", json_string("world (ISO 8855), at the design position, actuators removed"));
  json_object_set_new(c, "matrix", rows);
  return c;
}

/* The model as compiled: counts, every beam with its section stiffnesses per element (as
 * `ctbarig section` prints them) and every force element, for the run report. */
static json_t *model_json(const Model *m) {
  static const char *const tests[] = {"static_load", "modes", "wheel_travel"};
  static const char *const kinds[] = {"bush", "spring", "damper", "bump stop"};
  json_t *o = json_object(), *beams = json_array(), *forces = json_array();
  json_object_set_new(o, "test", json_string(tests[m->test.type]));
  json_object_set_new(o, "bodies", json_integer(m->nbody));
  json_object_set_new(o, "beam_elements", json_integer(m->nelem));
  json_object_set_new(o, "force_elements", json_integer(m->nforce));
  json_object_set_new(o, "loads", json_integer(m->nload));
  for (int b = 0; b < m->nbeam; b++) {
    const ModelBeam *beam = &m->beam[b];
    json_t *j = json_object(), *el = json_array();
    json_object_set_new(j, "name", json_string(beam->name));
    json_object_set_new(j, "length_mm", number(beam->length * 1e3));
    json_object_set_new(j, "theory", json_string(beam->theory_eb ? "Euler-Bernoulli" : "Timoshenko"));
    if (beam->thin_walled) {
      char wt[160];
      json_object_set_new(j, "warping", json_string(model_warping_text(beam, wt, sizeof wt)));
      json_object_set_new(j, "torsion_stiffness_Nm_per_deg", number(beam->torsion_Nm_rad * M_PI / 180));
      json_object_set_new(j, "torsion_stiffness_st_venant_Nm_per_deg", number(beam->torsion_free_Nm_rad * M_PI / 180));
    }
    for (int e = beam->first_elem; e < beam->first_elem + beam->elements; e++) {
      const BeamElement *be = &m->elem[e];
      json_array_append_new(el, json_pack("{s:o, s:o, s:o, s:o, s:o, s:o}", "length_mm", number(be->L * 1e3), "EA_N",
                                          number(be->k[0] * be->L), "GJ_N_m2", number(be->k[3] * be->L), "EIyy_N_m2",
                                          number(be->k[4] * be->L), "EIzz_N_m2", number(be->k[5] * be->L),
                                          "shear_z_N_per_mm", number(be->k[2] * 1e-3)));
    }
    json_object_set_new(j, "elements", el);
    json_array_append_new(beams, j);
  }
  for (int f = 0; f < m->nforce; f++) {
    const ModelForce *fe = &m->force[f];
    json_array_append_new(forces, json_pack("{s:s, s:s, s:s, s:s}", "name", fe->name, "type", kinds[fe->type], "from",
                                            m->body[fe->body_a].name, "to", m->body[fe->body_b].name));
  }
  json_object_set_new(o, "beams", beams);
  json_object_set_new(o, "force_element_list", forces);
  return o;
}

int output_summary(const char *path, const Model *m, const Channels *ch, const KpiSet *kpi,
                   const RunInfo *info, char *err, size_t errlen) {
  json_t *root = json_object();
  json_object_set_new(root, "rig", json_string(m->rig));
  json_object_set_new(root, "file", json_string(m->file));
  json_object_set_new(root, "status", json_string(info->status));
  json_object_set_new(root, "message", json_string(info->message ? info->message : ""));
  json_t *k = json_object(), *ku = json_object(), *cu = json_object();
  for (int i = 0; kpi && i < kpi->n; i++) {
    json_object_set_new(k, kpi->kpi[i].name, number(kpi->kpi[i].value));
    json_object_set_new(ku, kpi->kpi[i].name, json_string(kpi->kpi[i].unit));
  }
  for (int c = 0; ch && c < ch->nchan; c++)
    json_object_set_new(cu, ch->def[c].name, json_string(ch->def[c].unit));
  json_t *units = json_object();
  json_object_set_new(units, "kpi", ku);
  json_object_set_new(units, "channels", cu);
  json_object_set_new(units, "files", json_string("mm, N, N mm, deg, kg, s, MPa"));
  json_object_set_new(root, "kpi", k);
  json_object_set_new(root, "units", units);
  json_object_set_new(root, "solver", solver_json(m, info));
  json_object_set_new(root, "model", model_json(m));
  json_object_set_new(root, "settle", m->test.type == TEST_MODES ? json_null() : settle_json(m, info));
  json_t *ex = json_object(); /* tables run past their rows (extrapolated linearly) */
  for (int f = 0; info->extrapolated && f < m->nforce; f++)
    if (info->extrapolated[f] > 0) json_object_set_new(ex, m->force[f].name, json_integer(info->extrapolated[f]));
  json_object_set_new(root, "table_extrapolated_steps", ex);
  json_t *warnings = json_array(); /* what the compiler accepted with a warning */
  for (int i = 0; i < m->nwarning; i++) json_array_append_new(warnings, json_string(m->warning[i]));
  json_object_set_new(root, "warnings", warnings);
  if (info->compare) {
    json_t *c = json_object();
    json_object_set_new(c, "reference", json_string(m->compare.reference));
    json_object_set_new(c, "status", json_string(info->compare->failed ? "fail" : "pass"));
    json_object_set_new(c, "checks", json_integer(info->compare->n));
    json_object_set_new(c, "failed", json_integer(info->compare->failed));
    json_object_set_new(c, "report", json_string("compare/compare.json"));
    json_object_set_new(root, "compare", c);
  }
  if (info->result && info->result->has_compliance)
    json_object_set_new(root, "wheel_centre_compliance", compliance_json(info->result));
  if (info->result && m->test.type == TEST_WHEEL_TRAVEL)
    json_object_set_new(root, "quasi_static_points", json_integer(info->result->points));
  json_object_set_new(root, "steps", json_integer(info->steps));
  json_object_set_new(root, "simulated_time_s", json_real(info->sim_time));
  json_object_set_new(root, "wall_time_s", number(info->result ? info->result->wall_time : NAN));
  errno = 0;
  int rc = json_dump_file(root, path, JSON_INDENT(2) | JSON_REAL_PRECISION(10));
  json_decref(root);
  if (rc != 0) {
    snprintf(err, errlen, "%s: write failed: %s", path, strerror(errno ? errno : EIO));
    return -1;
  }
  return 0;
}
