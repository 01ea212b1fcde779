/* junit.c (run): a rig with a compare block that failed before its comparison (it did not
 * settle, diverged, could not draw a plot) still leaves DIR/compare/junit.xml, with one failing
 * test case: on a JUnit dashboard it is red, not missing. */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "run/run.h"

static void xml_text(FILE *f, const char *s) {
  for (; *s; s++) switch (*s) {
      case '&': fputs("&amp;", f); break;
      case '<': fputs("&lt;", f); break;
      case '>': fputs("&gt;", f); break;
      case '"': fputs("&quot;", f); break;
      default: fputc(*s, f);
    }
}

int run_junit_failure(const char *dir, const Model *m, const char *status, const char *message, char *err,
                      size_t errlen) {
  char path[OUTPUT_PATH_MAX + 32];
  snprintf(path, sizeof path, "%s/compare", dir);
  if (mkdir(path, 0777) != 0 && errno != EEXIST) {
    snprintf(err, errlen, "%.4000s: cannot create: %s", path, strerror(errno));
    return -1;
  }
  snprintf(path, sizeof path, "%s/compare/junit.xml", dir);
  FILE *f = fopen(path, "w");
  if (!f) {
    snprintf(err, errlen, "%.4000s: cannot write: %s", path, strerror(errno));
    return -1;
  }
  fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n  <testsuite name=\"", f);
  xml_text(f, m->rig);
  fputs("\" tests=\"1\" failures=\"1\" errors=\"0\">\n    <testcase classname=\"", f);
  xml_text(f, m->rig);
  fputs("\" name=\"run\">\n      <failure message=\"", f);
  xml_text(f, status);
  fputs(": ", f);
  xml_text(f, message);
  fputs("\"/>\n    </testcase>\n  </testsuite>\n</testsuites>\n", f);
  return output_fclose(f, path, err, errlen);
}
