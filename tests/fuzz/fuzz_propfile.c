/* fuzz_propfile.c: libFuzzer target for the Adams/Car property-file reader (src/propfile/):
 * the bytes are parsed as TeimOrbit text (teim_parse, from memory) and, written to a file in
 * the fuzz sandbox, read as each of the four kinds (.bus, .spr, .dpr, .bum), whose readers
 * check the header, the units, the blocks and the curves. Any input must end in laws or in a
 * one-line "FILE:LINE:COL: what is wrong". */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "propfile/adams.h"
#include "propfile/teimorbit.h"
#include "sandbox.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int input_fd;
static char input[320];

int LLVMFuzzerInitialize(int *argc, char ***argv) {
  (void)argc, (void)argv;
  input_fd = sandbox_file("input", input, sizeof input);
  return 0;
}

/* A reader's result: 0 with laws whose tables are well formed, or a one-line error. */
static void check_law(const Law *l) {
  if (!l->tabular) return;
  if (l->table.n < 2 || l->table.n > TABLE_MAX) abort();
  for (int i = 1; i < l->table.n; i++)
    if (!(l->table.x[i] > l->table.x[i - 1])) abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char err[1024] = "";
  TeimFile f;
  if (teim_parse("input", (const char *)data, size, &f, err, sizeof err) == 0) teim_free(&f);
  else sandbox_check_error(err);
  sandbox_rewrite(input_fd, data, size);
  sandbox_arm(1);
  static AdamsBushing bus; /* large: kept off the stack */
  AdamsSpring spr;
  AdamsDamper dpr;
  AdamsBumpStop bum;
  if (adams_read_bushing(input, &bus, err, sizeof err) == 0)
    for (int k = 0; k < 6; k++) check_law(&bus.stiffness[k]);
  else
    sandbox_check_error(err);
  if (adams_read_spring(input, &spr, err, sizeof err) == 0) check_law(&spr.force);
  else sandbox_check_error(err);
  if (adams_read_damper(input, &dpr, err, sizeof err) == 0) check_law(&dpr.force);
  else sandbox_check_error(err);
  if (adams_read_bumpstop(input, &bum, err, sizeof err) == 0) check_law(&bum.force);
  else sandbox_check_error(err);
  sandbox_arm(0);
  return 0;
}
