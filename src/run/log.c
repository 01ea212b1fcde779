/* log.c (run): what run.log says of the model (bodies, force elements, welds and hinges,
 * beams with their stiffnesses, the test) and of the tables a run extrapolated. */
#include <math.h>
#include <stdio.h>

#include "run/run.h"

void run_log_model(FILE *log, const Model *m) {
  fprintf(log, "rig %s (%s)\n", m->rig, m->file);
  fprintf(log, "model: %d bodies, %d beam elements, %d force elements, %d loads\n", m->nbody, m->nelem, m->nforce,
          m->nload);
  for (int f = 0; f < m->nforce; f++) {
    static const char *const kinds[] = {"bush", "spring", "damper", "bump stop"};
    const ModelForce *fe = &m->force[f];
    fprintf(log, "  %s %s: %s -> %s\n", kinds[fe->type], fe->name, m->body[fe->body_a].name, m->body[fe->body_b].name);
  }
  for (int i = 0; i < m->nbody; i++)
    if (m->body[i].weld >= 0)
      fprintf(log, "  %s %s %s\n", m->body[i].name, m->body[i].hinge ? "on a revolute joint to" : "welded to",
              m->body[m->body[i].weld].name);
  for (int b = 0; b < m->nbeam; b++) {
    const ModelBeam *beam = &m->beam[b];
    const char *theory = beam->theory_eb ? "Euler-Bernoulli" : "Timoshenko";
    if (beam->thin_walled) {
      char wt[160];
      fprintf(log,
              "torsion beam %s: L = %.6g mm, %d regions, %d elements, %s, warping %s, torsion stiffness "
              "%.6g N m/deg (St-Venant only %.6g); per element: ctbarig section\n",
              beam->name, beam->length * 1e3, beam->nregion, beam->elements, theory,
              model_warping_text(beam, wt, sizeof wt), beam->torsion_Nm_rad * M_PI / 180,
              beam->torsion_free_Nm_rad * M_PI / 180);
      continue;
    }
    fprintf(log,
            "beam %s: L = %.6g mm, %d elements, %s, EA = %.6g N, GJ = %.6g N m^2, EIyy = %.6g N m^2, "
            "EIzz = %.6g N m^2, kGA = %.6g / %.6g N\n",
            beam->name, beam->length * 1e3, beam->elements, theory, beam->props.EA, beam->props.GJ,
            beam->props.EIyy, beam->props.EIzz, beam->props.kGAy, beam->props.kGAz);
  }
  if (m->test.type == TEST_MODES)
    fprintf(log, "test: modes, the first %d natural frequencies of the linearised model\n", m->test.modes);
  else if (m->test.type == TEST_WHEEL_TRAVEL)
    fprintf(log, "test: wheel_travel, %s, %s input, amplitude %.6g %s, period %.6g s, %s, step %.6g s\n",
            model_travel_name(&m->test), model_input_name(&m->test),
            m->test.amplitude * (m->test.travel == TRAVEL_ROLL ? 180.0 / M_PI : 1e3),
            m->test.travel == TRAVEL_ROLL ? "deg" : "mm", m->test.period,
            m->test.dynamic ? "dynamic" : "quasi-static", m->test.step);
  else
    fprintf(log, "test: static_load, %s solver, %s integrator, step %.6g s, ramp %.6g s, max %.6g s\n",
            m->test.static_solver ? "static" : "dynamic", m->test.solver == SOLVER_EXPLICIT ? "explicit" : "implicit",
            m->test.step, m->test.ramp,
            m->test.max_time);
}

void run_log_extrapolation(const RunOptions *o, const Model *m, const long *extrapolated, long steps, FILE *log) {
  for (int f = 0; extrapolated && f < m->nforce; f++)
    if (extrapolated[f] > 0) {
      fprintf(log, "warning: %s: its table was extrapolated (linearly, with the end segment's slope) in %ld steps\n",
              m->force[f].name, extrapolated[f]);
      if (!o->quiet)
        fprintf(stderr, "ctbarig: warning: %s: table extrapolated beyond its rows in %ld of %ld steps\n",
                m->force[f].name, extrapolated[f], steps);
    }
}

