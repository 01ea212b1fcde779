/* fuzz_propfile.c: libFuzzer target for the Adams/Car property-file reader (src/propfile/): the
 * bytes through the TeimOrbit parser (teim_parse, a NUL-terminated copy of the len bytes) and,
 * written to a file in the fuzz sandbox (the readers take a path), through each of the four
 * readers (.bus, .spr, .dpr, .bum: header, units, curves into SI laws). Any input must end in
 * a result or in a one-line error. */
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
  input_fd = sandbox_file("input.bus", input, sizeof input);
  return 0;
}

/* The TeimOrbit grammar alone, from memory. */
static void parse(const uint8_t *data, size_t size) {
  char *text = malloc(size + 1), err[1024] = "";
  if (!text) return;
  memcpy(text, data, size);
  text[size] = '\0';
  TeimFile f;
  if (teim_parse("input.bus", text, size, &f, err, sizeof err) == 0) teim_free(&f);
  else sandbox_check_error(err);
  free(text);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static AdamsBushing bushing; /* Laws of 64-row tables: kept off the stack */
  static AdamsSpring spring;
  static AdamsDamper damper;
  static AdamsBumpStop bumpstop;
  char err[1024] = "";
  parse(data, size);
  sandbox_rewrite(input_fd, data, size);
  sandbox_arm(1);
  if (adams_read_bushing(input, &bushing, err, sizeof err)) sandbox_check_error(err);
  if (adams_read_spring(input, &spring, err, sizeof err)) sandbox_check_error(err);
  if (adams_read_damper(input, &damper, err, sizeof err)) sandbox_check_error(err);
  if (adams_read_bumpstop(input, &bumpstop, err, sizeof err)) sandbox_check_error(err);
  sandbox_arm(0);
  return 0;
}
