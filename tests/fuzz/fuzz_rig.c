/* fuzz_rig.c: libFuzzer target for the rig loader: the bytes as a rig file through
 * spec_load_string, the rig's own `set:` overrides (spec_apply_sets) and model_compile, as
 * `ctbarig check` does. The rig is named sandbox_dir()/rig.yaml, so its `!include`s and mesh
 * files resolve in the fuzz sandbox and nothing outside it is read (sandbox.h). Any input must
 * end in a Model or in a one-line error. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "model/model.h"
#include "sandbox.h"
#include "spec/spec.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static char name[320];
  if (!name[0]) sandbox_path("rig.yaml", name, sizeof name);
  char *text = malloc(size + 1);
  if (!text) return 0;
  memcpy(text, data, size);
  text[size] = '\0';
  SpecError err = {""};
  Model *m = NULL;
  sandbox_arm(1);
  Spec *s = spec_load_string(name, text, &err);
  if (s && spec_apply_sets(s, "set", &err) == 0) m = model_compile(s, &err);
  sandbox_arm(0);
  if (!m) sandbox_check_error(err.msg);
  model_free(m);
  spec_free(s);
  free(text);
  return 0;
}
