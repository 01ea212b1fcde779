/* fuzz_compare.c: libFuzzer target for the readers of `ctbarig compare`: the bytes, written to
 * a file in the fuzz sandbox (both readers take a path), are read
 *   - as a CSV table (cmp_table_read) and, when that succeeds, compared with itself and with a
 *     fixed two-column reference over its first column (cmp_run: pairing, sorting,
 *     interpolation, units), and
 *   - as the summary.json of both a result and a reference whose KPI 'k' has a tolerance
 *     (cmp_run's KPI reader, over a fixed table).
 * Any input must end in a comparison or in a one-line error. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "compare/compare.h"
#include "sandbox.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static const char FIXED[] = "# a fixed reference\nx [mm], y [N]\n0, 1\n1.5, 2\n3, -4\n";

static int input_fd;
static char input[320], fixed[320];
static CmpReport report; /* large: kept off the stack */

int LLVMFuzzerInitialize(int *argc, char ***argv) {
  (void)argc, (void)argv;
  input_fd = sandbox_file("input", input, sizeof input);
  sandbox_rewrite(sandbox_file("fixed.csv", fixed, sizeof fixed), (const uint8_t *)FIXED, sizeof FIXED - 1);
  return 0;
}

/* cmp_run with tolerances `tols` (NULL-terminated) over x; 0 or the checked one-line error. */
static void compare(const char *result, const char *reference, const char *x, const char *const *tols,
                    const char *summary) {
  static CmpOptions o;
  char err[1024] = "";
  memset(&o, 0, sizeof o);
  o.x = x;
  for (; *tols; tols++)
    if (cmp_parse_tol(*tols, &o.tol[o.ntol++], err, sizeof err)) abort(); /* fixed, valid texts */
  o.result_summary = o.reference_summary = summary;
  if (cmp_run(result, reference, &o, &report, err, sizeof err)) sandbox_check_error(err);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static const char *const every[] = {"*=1%", NULL}, *const absolute[] = {"*=0.5", NULL};
  static const char *const kpi[] = {"k=1%", "*=1%", NULL};
  CmpTable t;
  char err[1024] = "";
  sandbox_rewrite(input_fd, data, size);
  sandbox_arm(1);
  if (cmp_table_read(input, &t, err, sizeof err) == 0) {
    char x[CMP_NAME];
    memcpy(x, t.col[0].name, sizeof x);
    cmp_table_free(&t);
    compare(input, input, x, every, NULL);
    compare(input, fixed, "x", absolute, NULL);
  } else {
    sandbox_check_error(err);
  }
  compare(fixed, fixed, "x", kpi, input);
  sandbox_arm(0);
  return 0;
}
