/* test_modes.c: natural frequencies of the linearised model against closed forms for the
 * Table 1 bar (steel 6 x 110 mm, L = 1 m, clamped-free), 32 Euler-Bernoulli elements:
 *   bending  f = lambda^2 / (2 pi) sqrt(EI / (rho A L^4)), lambda = 1.8751, 4.6941, 7.8548
 *   torsion  f = 1 / (4 L) sqrt(G J / (rho Ip))  (J: Roark's series for the rectangle). */
#include <stdio.h>

#include "check.h"
#include "model/model.h"
#include "scenario/scenario.h"
#include "spec/spec.h"

int main(void) {
  SpecError err;
  Spec *spec = spec_load(CTBARIG_SOURCE_DIR "/rigs/cantilever_table1.yaml", &err);
  CHECK(spec != NULL);
  CHECK(spec_set(spec, "test={type: modes, count: 6}", &err) == 0);
  CHECK(spec_set(spec, "model.beams.beam.elements=32", &err) == 0);
  CHECK(spec_set(spec, "model.beams.beam.theory=euler_bernoulli", &err) == 0);
  Model *m = model_compile(spec, &err);
  if (!m) {
    fprintf(stderr, "%s\n", err.msg);
    return 1;
  }
  double hz[6], share[6][6];
  char e[256];
  CHECK(scenario_linear_modes(m, 6, hz, share, e, sizeof e) == 0);

  const double E = 210e9, G = E / 2.6, rho = 7850, A = 0.006 * 0.11, L = 1.0;
  const double Iyy = 0.006 * 0.11 * 0.11 * 0.11 / 12, Izz = 0.11 * 0.006 * 0.006 * 0.006 / 12;
  const double a = 0.055, b = 0.003;
  const double J = a * b * b * b * (16.0 / 3 - 3.36 * b / a * (1 - pow(b / a, 4) / 12));
  const double c = 1.0 / (2 * M_PI);
  const double weak1 = 1.8751 * 1.8751 * c * sqrt(E * Izz / (rho * A * pow(L, 4)));
  const double weak2 = 4.6941 * 4.6941 * c * sqrt(E * Izz / (rho * A * pow(L, 4)));
  const double weak3 = 7.8548 * 7.8548 * c * sqrt(E * Izz / (rho * A * pow(L, 4)));
  const double strong1 = 1.8751 * 1.8751 * c * sqrt(E * Iyy / (rho * A * pow(L, 4)));
  const double torsion1 = 1.0 / (4 * L) * sqrt(G * J / (rho * (Iyy + Izz)));
  printf("modes [Hz]: %.4f %.4f %.4f %.4f %.4f %.4f\n", hz[0], hz[1], hz[2], hz[3], hz[4], hz[5]);
  printf("closed form: weak %.4f %.4f %.4f, torsion %.4f, strong %.4f\n", weak1, weak2, weak3, torsion1, strong1);
  /* Order for this bar: weak 1, weak 2, torsion 1, weak 3, strong 1. */
  CHECK_REL(hz[0], weak1, 2e-3);
  CHECK_REL(hz[1], weak2, 3e-3);
  CHECK_REL(hz[2], torsion1, 2e-3);
  CHECK_REL(hz[3], weak3, 5e-3);
  CHECK_REL(hz[4], strong1, 5e-3);
  /* and the modes are what they claim: energy mostly in the expected direction */
  CHECK(share[0][1] > 0.9);
  CHECK(share[2][3] > 0.9);
  CHECK(share[4][2] > 0.9);
  model_free(m);
  spec_free(spec);
  return check_report("test_modes");
}
