/* compare.c: channel-by-channel comparison of a result with a reference (see compare.h). */
#include "compare/compare.h"

#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "util/file.h"
#include "cli/cli.h"
#include "util/number.h"
#include "util/units.h"

int cmp_parse_tol(const char *text, CmpTol *t, char *err, size_t errlen) {
  const char *eq = strchr(text, '=');
  if (!eq || eq == text || (size_t)(eq - text) >= CMP_NAME) {
    snprintf(err, errlen, "--tol %s: want NAME=3%% (relative) or NAME=0.02 (absolute)", text);
    return -1;
  }
  memset(t, 0, sizeof *t);
  memcpy(t->name, text, (size_t)(eq - text));
  if (number_parse_tolerance(eq + 1, &t->value, &t->relative)) {
    snprintf(err, errlen, "--tol %s: the tolerance must be a finite number > 0, optionally with %%", text);
    return -1;
  }
  return 0;
}

int cmp_parse_map(const char *text, CmpOptions *o, char *err, size_t errlen) {
  const char *eq = strchr(text, '=');
  if (!eq || eq == text || !eq[1] || (size_t)(eq - text) >= CMP_NAME || strlen(eq + 1) >= CMP_NAME) {
    snprintf(err, errlen, "--map %s: want REFERENCE_NAME=OUR_NAME", text);
    return -1;
  }
  if (o->nmap >= CMP_MAX) {
    snprintf(err, errlen, "--map: at most %d", CMP_MAX);
    return -1;
  }
  memcpy(o->map_ref[o->nmap], text, (size_t)(eq - text));
  o->map_ref[o->nmap][eq - text] = '\0';
  snprintf(o->map_res[o->nmap], CMP_NAME, "%s", eq + 1);
  o->nmap++;
  return 0;
}

/* Our name of reference column `name`. */
static const char *mapped(const CmpOptions *o, const char *name) {
  for (int i = 0; i < o->nmap; i++)
    if (strcmp(o->map_ref[i], name) == 0) return o->map_res[i];
  return name;
}

int cmp_reference_column(const CmpOptions *o, const CmpTable *ref, const char *name) {
  for (int c = 0; c < ref->ncol; c++)
    if (strcmp(mapped(o, ref->col[c].name), name) == 0) return c;
  return -1;
}

static const CmpTol *tol_for(const CmpOptions *o, const char *name, int *explicit_) {
  for (int i = 0; i < o->ntol; i++)
    if (strcmp(o->tol[i].name, name) == 0) return *explicit_ = 1, &o->tol[i];
  for (int i = 0; i < o->ntol; i++)
    if (strcmp(o->tol[i].name, "*") == 0) return *explicit_ = 0, &o->tol[i];
  return NULL;
}

static int check_channel(const CmpTable *res, const CmpTable *ref, int xr, int xf, int cr, int cf, const CmpTol *tol,
                         CmpCheck *ck, char *err, size_t errlen) {
  CmpPoint *a = cmp_curve(res->col[xr].v, res->col[cr].v, res->nrow);
  if (!a) {
    snprintf(err, errlen, "out of memory");
    return -1;
  }
  const double lo = a[0].x, hi = a[res->nrow - 1].x;
  double rmin = INFINITY, rmax = -INFINITY, peak = 0.0, sum2 = 0.0;
  for (size_t i = 0; i < ref->nrow; i++) {
    rmin = fmin(rmin, ref->col[xf].v[i]);
    rmax = fmax(rmax, ref->col[xf].v[i]);
  }
  ck->points = 0;
  ck->max_err = 0.0;
  for (size_t i = 0; i < ref->nrow; i++) {
    const double x = ref->col[xf].v[i];
    if (x < lo || x > hi) continue;
    peak = fmax(peak, fabs(ref->col[cf].v[i]));
  }
  /* the same x values in the same order (the same rig's points): compare row by row */
  int paired = res->nrow == ref->nrow;
  for (size_t i = 0; paired && i < ref->nrow; i++) {
    const double u = res->col[xr].v[i], v = ref->col[xf].v[i];
    paired = fabs(u - v) <= 1e-9 * fmax(1.0, fmax(fabs(u), fabs(v)));
  }
  for (size_t i = 0; i < ref->nrow; i++) {
    const double x = ref->col[xf].v[i];
    if (x < lo || x > hi) continue;
    const double y = paired ? res->col[cr].v[i] : cmp_curve_at(a, res->nrow, x);
    const double e = y - ref->col[cf].v[i];
    if (fabs(e) >= ck->max_err) ck->max_err = fabs(e), ck->x_at_max = x;
    sum2 += e * e;
    ck->points++;
  }
  free(a);
  if (ck->points == 0) {
    snprintf(err, errlen, "the x ranges do not overlap: result %s from %g to %g, reference from %g to %g",
             res->col[xr].name, lo, hi, rmin, rmax);
    return -1;
  }
  const double span = rmax - rmin, covered = fmin(hi, rmax) - fmax(lo, rmin);
  ck->overlap = span > 0.0 ? covered / span : 1.0;
  ck->rms_err = sqrt(sum2 / (double)ck->points);
  ck->limit = tol->relative ? tol->value * peak : tol->value;
  ck->pass = ck->max_err <= ck->limit;
  return 0;
}

/* KPIs of a summary.json: the "kpi" object. */
static json_t *kpis_of(const char *path, char *err, size_t errlen) {
  json_error_t je;
  char *text, why[128];
  size_t len;
  if (file_read(path, FILE_READ_MAX, &text, &len, why, sizeof why)) {
    snprintf(err, errlen, "%s: cannot read: %s", path, why);
    return NULL;
  }
  json_t *root = json_loadb(text, len, 0, &je);
  free(text);
  json_t *k = root ? json_object_get(root, "kpi") : NULL;
  if (!root || !json_is_object(k)) {
    if (root) snprintf(err, errlen, "%s: no 'kpi' object", path);
    else snprintf(err, errlen, "%s:%d:%d: not JSON: %s", path, je.line, je.column, je.text);
    json_decref(root);
    return NULL;
  }
  json_incref(k);
  json_decref(root);
  return k;
}

static int check_kpis(const CmpOptions *o, CmpReport *r, char *err, size_t errlen) {
  int wanted = 0;
  json_t *res = NULL, *ref = NULL;
  for (int i = 0; i < o->ntol; i++) wanted |= strcmp(o->tol[i].name, "*") != 0;
  if (!o->reference_summary) return 0;
  if (!o->result_summary) {
    snprintf(err, errlen, "a reference summary needs the result's summary.json (give a run directory)");
    return -1;
  }
  if (!(res = kpis_of(o->result_summary, err, errlen)) || !(ref = kpis_of(o->reference_summary, err, errlen))) {
    json_decref(res);
    return -1;
  }
  for (int i = 0; wanted && i < o->ntol; i++) {
    const json_t *a = json_object_get(res, o->tol[i].name), *b = json_object_get(ref, o->tol[i].name);
    if (!a && !b) continue; /* a channel's tolerance */
    if (!json_is_number(a) || !json_is_number(b)) {
      snprintf(err, errlen, "KPI '%s' is not a number in both summaries", o->tol[i].name);
      json_decref(res), json_decref(ref);
      return -1;
    }
    if (r->n >= CMP_MAX) break;
    CmpCheck *ck = &r->check[r->n++];
    memset(ck, 0, sizeof *ck);
    snprintf(ck->name, sizeof ck->name, "%s", o->tol[i].name);
    ck->is_kpi = 1;
    ck->result = json_number_value(a);
    ck->reference = json_number_value(b);
    ck->max_err = fabs(ck->result - ck->reference);
    ck->limit = o->tol[i].relative ? o->tol[i].value * fabs(ck->reference) : o->tol[i].value;
    ck->pass = ck->max_err <= ck->limit;
    ck->points = 1;
    ck->overlap = 1.0;
    r->failed += !ck->pass;
  }
  json_decref(res), json_decref(ref);
  return 0;
}

/* ", did you mean 'x'?" with the closest column of t to name (by our names: a reference's
 * through the map), or ", the reference's columns: a, b, ..." when none is close. */
static void missing_hint(const CmpOptions *o, const CmpTable *t, int reference, const char *name, char *hint,
                         size_t len) {
  const char *names[CMP_MAX + 1];
  int n = 0;
  for (int c = 0; c < t->ncol && n < CMP_MAX; c++) names[n++] = reference ? mapped(o, t->col[c].name) : t->col[c].name;
  names[n] = NULL;
  const char *near = cli_nearest(name, names);
  if (near) {
    snprintf(hint, len, " (did you mean '%s'?%s)", near, reference ? " or give --map REFERENCE_NAME=OUR_NAME" : "");
    return;
  }
  size_t k = (size_t)snprintf(hint, len, " (the %s's columns:", reference ? "reference" : "result");
  for (int i = 0; i < n && k < len; i++) k += (size_t)snprintf(hint + k, len - k, "%s %s", i ? "," : "", names[i]);
  if (k < len) snprintf(hint + k, len - k, ")");
}

/* Reference column f into the result's unit `to` (kN to N, m to mm, rad to deg, ...) when both
 * name a unit and they differ: 0, or -1 with err when they measure different things. */
static int convert(CmpTable *ref, int f, const char *to, const char *name, char *err, size_t errlen) {
  CmpColumn *col = &ref->col[f];
  if (!col->unit[0] || !to[0] || strcmp(col->unit, to) == 0) return 0;
  double scale;
  if (unit_conversion(col->unit, to, &scale)) {
    snprintf(err, errlen, "'%s' is in %s in the result but in %s in the reference, which do not convert", name, to,
             col->unit);
    return -1;
  }
  for (size_t i = 0; i < ref->nrow; i++) col->v[i] *= scale;
  snprintf(col->unit, sizeof col->unit, "%s", to);
  return 0;
}

int cmp_run(const char *result_csv, const char *reference_csv, const CmpOptions *o, CmpReport *r, char *err,
            size_t errlen) {
  memset(r, 0, sizeof *r);
  CmpTable res, ref;
  if (cmp_table_read(result_csv, &res, err, errlen)) return -1;
  if (cmp_table_read(reference_csv, &ref, err, errlen)) {
    cmp_table_free(&res);
    return -1;
  }
  int rc = -1;
  const int xr = o->x ? cmp_table_find(&res, o->x) : -1, xf = o->x ? cmp_reference_column(o, &ref, o->x) : -1;
  if (!o->x) {
    snprintf(err, errlen, "give the x channel (--x NAME)");
    goto done;
  }
  if (xr < 0 || xf < 0) {
    char hint[600];
    missing_hint(o, xr < 0 ? &res : &ref, xr < 0 ? 0 : 1, o->x, hint, sizeof hint);
    snprintf(err, errlen, "the x channel '%s' is not in the %s%s", o->x, xr < 0 ? "result" : "reference", hint);
    goto done;
  }
  if (convert(&ref, xf, res.col[xr].unit, o->x, err, errlen)) goto done;
  snprintf(r->x_name, sizeof r->x_name, "%s", o->x);
  snprintf(r->x_unit, sizeof r->x_unit, "%s", res.col[xr].unit);
  for (int i = 0; i < o->ntol; i++) { /* every named tolerance must find its channel or KPI */
    const char *n = o->tol[i].name;
    if (strcmp(n, "*") == 0 || (cmp_table_find(&res, n) >= 0 && cmp_reference_column(o, &ref, n) >= 0)) continue;
    int kpi = 0;
    if (o->reference_summary && o->result_summary) {
      json_t *a = kpis_of(o->result_summary, err, errlen);
      kpi = a && json_object_get(a, n);
      json_decref(a);
    }
    if (!kpi) {
      char hint[600];
      const int in_res = cmp_table_find(&res, n) >= 0;
      missing_hint(o, in_res ? &ref : &res, in_res, n, hint, sizeof hint);
      snprintf(err, errlen, "--tol %s: no channel '%s' in the %s%s%s", n, n, in_res ? "reference" : "result",
               o->reference_summary ? " and no such KPI" : "", hint);
      goto done;
    }
  }
  for (int c = 0; c < res.ncol; c++) {
    if (c == xr) continue;
    const int f = cmp_reference_column(o, &ref, res.col[c].name);
    int explicit_ = 0;
    const CmpTol *tol = f >= 0 ? tol_for(o, res.col[c].name, &explicit_) : NULL;
    if (!tol) continue;
    if (r->n >= CMP_MAX) break;
    CmpCheck *ck = &r->check[r->n];
    memset(ck, 0, sizeof *ck);
    snprintf(ck->reference_unit, sizeof ck->reference_unit, "%s", ref.col[f].unit);
    if (convert(&ref, f, res.col[c].unit, res.col[c].name, err, errlen)) goto done;
    snprintf(ck->name, sizeof ck->name, "%s", res.col[c].name);
    snprintf(ck->unit, sizeof ck->unit, "%s", res.col[c].unit);
    if (check_channel(&res, &ref, xr, xf, c, f, tol, ck, err, errlen)) goto done;
    r->failed += !ck->pass;
    r->n++;
  }
  if (check_kpis(o, r, err, errlen)) goto done;
  if (r->n == 0) {
    snprintf(err, errlen, "nothing to compare: no channel of the reference has a tolerance (--tol NAME=..., or --tol '*=1%%')");
    goto done;
  }
  rc = 0;
done:
  cmp_table_free(&res);
  cmp_table_free(&ref);
  return rc;
}
