/* report.c (compare): compare.json and junit.xml of a comparison, for people and CI systems
 * (every channel and KPI checked is a JUnit test case; a failure names its largest error). */
#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "compare/compare.h"

static json_t *num(double v) { return isfinite(v) ? json_real(v) : json_null(); }

static int write_json(const char *path, const char *result, const char *reference, const CmpOptions *o,
                      const CmpReport *r, char *err, size_t errlen) {
  json_t *root = json_object(), *checks = json_array();
  json_object_set_new(root, "name", json_string(o->title ? o->title : "compare"));
  json_object_set_new(root, "result", json_string(result));
  json_object_set_new(root, "reference", json_string(reference));
  json_object_set_new(root, "x", json_string(r->x_name));
  json_object_set_new(root, "status", json_string(r->failed ? "fail" : "pass"));
  json_object_set_new(root, "failed", json_integer(r->failed));
  for (int i = 0; i < r->n; i++) {
    const CmpCheck *c = &r->check[i];
    json_t *j = json_object();
    json_object_set_new(j, "name", json_string(c->name));
    json_object_set_new(j, "kind", json_string(c->is_kpi ? "kpi" : "channel"));
    json_object_set_new(j, "unit", json_string(c->unit));
    if (c->reference_unit[0] && strcmp(c->reference_unit, c->unit) != 0)
      json_object_set_new(j, "reference_unit", json_string(c->reference_unit)); /* converted from */
    json_object_set_new(j, "pass", json_boolean(c->pass));
    json_object_set_new(j, "max_error", num(c->max_err));
    json_object_set_new(j, "limit", num(c->limit));
    if (c->is_kpi) {
      json_object_set_new(j, "result", num(c->result));
      json_object_set_new(j, "reference", num(c->reference));
    } else {
      json_object_set_new(j, "rms_error", num(c->rms_err));
      json_object_set_new(j, "x_at_max_error", num(c->x_at_max));
      json_object_set_new(j, "points", json_integer((json_int_t)c->points));
      json_object_set_new(j, "overlap", num(c->overlap));
    }
    json_array_append_new(checks, j);
  }
  json_object_set_new(root, "checks", checks);
  const int rc = json_dump_file(root, path, JSON_INDENT(2) | JSON_REAL_PRECISION(10));
  json_decref(root);
  if (rc) snprintf(err, errlen, "%s: write failed: %s", path, strerror(errno ? errno : EIO));
  return rc ? -1 : 0;
}

static void xml_text(FILE *f, const char *s) {
  for (; *s; s++) {
    switch (*s) {
      case '&': fputs("&amp;", f); break;
      case '<': fputs("&lt;", f); break;
      case '>': fputs("&gt;", f); break;
      case '"': fputs("&quot;", f); break;
      default: fputc(*s, f);
    }
  }
}

static int write_junit(const char *path, const CmpOptions *o, const CmpReport *r, char *err, size_t errlen) {
  FILE *f = fopen(path, "w");
  if (!f) {
    snprintf(err, errlen, "%s: cannot write: %s", path, strerror(errno));
    return -1;
  }
  const char *suite = o->title ? o->title : "compare";
  fprintf(f, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n  <testsuite name=\"");
  xml_text(f, suite);
  fprintf(f, "\" tests=\"%d\" failures=\"%d\" errors=\"0\">\n", r->n, r->failed);
  for (int i = 0; i < r->n; i++) {
    const CmpCheck *c = &r->check[i];
    fprintf(f, "    <testcase classname=\"");
    xml_text(f, suite);
    fprintf(f, "\" name=\"");
    xml_text(f, c->name);
    fprintf(f, "\">");
    if (!c->pass) {
      char msg[400];
      if (c->is_kpi)
        snprintf(msg, sizeof msg, "%s = %.6g against the reference %.6g: error %.6g, limit %.6g", c->name, c->result,
                 c->reference, c->max_err, c->limit);
      else
        snprintf(msg, sizeof msg, "%s: max error %.6g %s at %s = %.6g %s, limit %.6g %s (RMS %.6g)", c->name, c->max_err,
                 c->unit, r->x_name, c->x_at_max, r->x_unit, c->limit, c->unit, c->rms_err);
      fprintf(f, "\n      <failure message=\"");
      xml_text(f, msg);
      fprintf(f, "\"/>\n    ");
    }
    fprintf(f, "</testcase>\n");
  }
  fprintf(f, "  </testsuite>\n</testsuites>\n");
  const int failed = ferror(f);
  if (fclose(f) || failed) {
    snprintf(err, errlen, "%s: write failed: %s", path, strerror(errno ? errno : EIO));
    return -1;
  }
  return 0;
}

int cmp_write_reports(const char *result_csv, const char *reference_csv, const CmpOptions *o, const CmpReport *r,
                      char *err, size_t errlen) {
  char path[4096];
  snprintf(path, sizeof path, "%s/compare.json", o->out_dir);
  if (write_json(path, o->result_name ? o->result_name : result_csv, reference_csv, o, r, err, errlen)) return -1;
  snprintf(path, sizeof path, "%s/junit.xml", o->out_dir);
  return write_junit(path, o, r, err, errlen);
}
