/* test_input.c: the wheel travel test's input profile, u at a fraction of its period, and the
 * names of its travel modes and inputs. */
#include <math.h>

#include "model/model.h"

double model_travel_sign(const ModelTest *t, int w) {
  if (w == 0) return 1.0;
  switch (t->travel) {
    case TRAVEL_OPPOSITE:
    case TRAVEL_ROLL:
      return -1.0;
    case TRAVEL_PARALLEL:
      return 1.0;
    case TRAVEL_SINGLE:
      break;
  }
  return 0.0;
}

const char *model_travel_name(const ModelTest *t) {
  static const char *const names[] = {"opposite", "parallel", "single", "roll at constant axle load"};
  return names[t->travel];
}

const char *model_input_name(const ModelTest *t) {
  static const char *const names[] = {"sine", "ramp", "table", "load-case file"};
  return names[t->input];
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
    case INPUT_FILE: { /* the left pad's height of the case at s (s = k / (points - 1)) */
      const int k = (int)floor(s * (t->points - 1) + 0.5);
      return t->cases[k < 0 ? 0 : k >= t->points ? t->points - 1 : k][CASE_PAD_L];
    }
  }
  return 0.0;
}
