/* fuzz_set.c: libFuzzer target for `--set`: the bytes as one assignment PATH=VALUE applied with
 * spec_set to a shipped rig (rigs/cantilever_table1.yaml, whose beams, test and compare block
 * the README's and the tests' --set examples edit), then model_compile, as
 * `ctbarig check RIG --set BYTES` does. spec_set edits the tree in place, so the rig's text is
 * read once and parsed again for every input. The rig is named inside the fuzz sandbox, so a
 * path that an assignment sets (a mesh file) resolves there (sandbox.h). Any input must end
 * in a Model or in a one-line error. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/model.h"
#include "sandbox.h"
#include "spec/spec.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define RIG "cantilever_table1.yaml"

static char name[320];
static char *rig;

int LLVMFuzzerInitialize(int *argc, char ***argv) {
  (void)argc, (void)argv;
  FILE *f = fopen(CTBARIG_SOURCE_DIR "/rigs/" RIG, "rb");
  long len = -1;
  if (!f || fseek(f, 0, SEEK_END) || (len = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) ||
      !(rig = calloc((size_t)len + 1, 1)) || fread(rig, 1, (size_t)len, f) != (size_t)len) {
    perror("fuzz_set: rigs/" RIG);
    abort();
  }
  fclose(f);
  sandbox_path(RIG, name, sizeof name);
  return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char *set = malloc(size + 1);
  if (!set) return 0;
  memcpy(set, data, size);
  set[size] = '\0';
  SpecError err = {""};
  Model *m = NULL;
  sandbox_arm(1);
  Spec *s = spec_load_string(name, rig, &err);
  if (!s) {
    fprintf(stderr, "fuzz_set: the shipped rig does not load: %s\n", err.msg);
    abort();
  }
  if (spec_set(s, set, &err) == 0) m = model_compile(s, &err);
  sandbox_arm(0);
  if (!m) sandbox_check_error(err.msg);
  model_free(m);
  spec_free(s);
  free(set);
  return 0;
}
