/* overlay.c (compare): one overlay plot per checked channel: the result and the reference
 * over x, the tolerance band around the reference, and below it the error (result minus
 * reference at the reference's points) with its limits. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compare/compare.h"
#include "output/plot.h"

static int overlay(PlotBatch *batch, const CmpTable *res, const CmpTable *ref, int xr, int xf, int cr, int cf,
                   const CmpCheck *ck, const CmpOptions *o, char *err, size_t errlen) {
  const size_t n = res->nrow, m = ref->nrow;
  CmpPoint *a = cmp_curve(res->col[xr].v, res->col[cr].v, n), *b = cmp_curve(ref->col[xf].v, ref->col[cf].v, m);
  double *buf = malloc((2 * n + 6 * m) * sizeof *buf);
  int rc = -1;
  if (!a || !b || !buf) {
    snprintf(err, errlen, "compare: out of memory");
    goto done;
  }
  double *ax = buf, *ay = ax + n, *bx = ay + n, *by = bx + m, *lo = by + m, *hi = lo + m, *ex = hi + m, *ey = ex + m;
  for (size_t i = 0; i < n; i++) ax[i] = a[i].x, ay[i] = a[i].y;
  size_t ne = 0;
  for (size_t i = 0; i < m; i++) {
    bx[i] = b[i].x, by[i] = b[i].y;
    lo[i] = b[i].y - ck->limit, hi[i] = b[i].y + ck->limit;
    if (b[i].x >= a[0].x && b[i].x <= a[n - 1].x) ex[ne] = b[i].x, ey[ne++] = cmp_curve_at(a, n, b[i].x) - b[i].y;
  }
  char title[200], subtitle[300], xlabel[120], ylabel[120], elabel[120], path[4096];
  snprintf(title, sizeof title, "%s: %s", o->title ? o->title : "compare", ck->name);
  snprintf(subtitle, sizeof subtitle, "%s: max error %.4g %s (limit %.4g %s), RMS %.4g %s", ck->pass ? "pass" : "FAIL",
           ck->max_err, ck->unit, ck->limit, ck->unit, ck->rms_err, ck->unit);
  snprintf(xlabel, sizeof xlabel, "%s [%s]", o->x, res->col[xr].unit[0] ? res->col[xr].unit : "-");
  snprintf(ylabel, sizeof ylabel, "%s [%s]", ck->name, ck->unit[0] ? ck->unit : "-");
  snprintf(elabel, sizeof elabel, "error [%s]", ck->unit[0] ? ck->unit : "-");
  const PlotSeries series[2] = {{"result", ax, ay, (int)n, 0, 0}, {"reference", bx, by, (int)m, 1, 1}};
  const PlotSeries error = {"result - reference", ex, ey, (int)ne, 0, 1};
  const double limit = ck->limit;
  const PlotSpec spec = {.title = title, .subtitle = subtitle, .xlabel = xlabel, .ylabel = ylabel,
                         .width = 1280, .height = 720, .nseries = 2, .series = series,
                         .band_x = bx, .band_lo = lo, .band_hi = hi, .nband = (int)m, .band_label = "tolerance",
                         .lower = ne >= 2 ? &error : NULL, .lower_ylabel = elabel, .lower_limit = limit > 0.0 ? &limit : NULL};
  snprintf(path, sizeof path, "%s/overlay_%s.png", o->out_dir, ck->name);
  rc = plot_batch_write(batch, path, &spec, err, errlen);
done:
  free(a), free(b), free(buf);
  return rc;
}

int cmp_write_overlays(const char *result_csv, const char *reference_csv, const CmpOptions *o, const CmpReport *r,
                       char *err, size_t errlen) {
  CmpTable res, ref;
  if (cmp_table_read(result_csv, &res, err, errlen)) return -1;
  if (cmp_table_read(reference_csv, &ref, err, errlen)) {
    cmp_table_free(&res);
    return -1;
  }
  int rc = 0;
  const int xr = cmp_table_find(&res, o->x), xf = cmp_reference_column(o, &ref, o->x);
  PlotBatch *batch = plot_batch_create(); /* each PNG compressed while the next overlay is drawn */
  for (int i = 0; rc == 0 && i < r->n; i++) {
    if (r->check[i].is_kpi) continue;
    const int cr = cmp_table_find(&res, r->check[i].name), cf = cmp_reference_column(o, &ref, r->check[i].name);
    if (xr < 0 || xf < 0 || cr < 0 || cf < 0) continue;
    rc = overlay(batch, &res, &ref, xr, xf, cr, cf, &r->check[i], o, err, errlen);
  }
  char werr[1024];
  const int written = plot_batch_finish(batch, werr, sizeof werr);
  if (rc == 0 && written) snprintf(err, errlen, "%s", werr), rc = written;
  cmp_table_free(&res);
  cmp_table_free(&ref);
  return rc;
}
