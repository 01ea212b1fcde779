/* test_input.c: the wheel travel test's input profile, u at a fraction of its period. */
#include <math.h>

#include "model/model.h"

double model_travel_sign(const ModelTest *t, int w) {
  if (w == 0) return 1.0;
  return t->travel == TRAVEL_OPPOSITE ? -1.0 : t->travel == TRAVEL_PARALLEL ? 1.0 : 0.0;
}

double model_test_input(const ModelTest *t, double s) {
  const double A = t->amplitude;
  switch (t->input) {
    case INPUT_SINE:
      return A * sin(2.0 * M_PI * s);
    case INPUT_RAMP: { /* 0 -> A at 1/4 -> -A at 3/4 -> 0 */
      const double x = s - floor(s);
      if (x < 0.25) return 4.0 * A * x;
      if (x < 0.75) return A * (2.0 - 4.0 * x);
      return A * (4.0 * x - 4.0);
    }
    case INPUT_TABLE:
      return table_eval(&t->input_table, s * t->period, NULL, NULL);
  }
  return 0.0;
}
