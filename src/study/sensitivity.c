/* sensitivity.c (study): how much each parameter moves each KPI, and the plots.
 *
 * One-at-a-time studies: the KPI's change from the base design at the low and at the high end
 * of each parameter's range (the tornado's two bars). Sampled designs (full factorial, Latin
 * hypercube, CSV): standardised regression coefficients, SRC_j = b_j sd(x_j) / sd(y) of the
 * least-squares fit y = b_0 + sum b_j x_j over the designs whose test is ok (LAPACK dgels),
 * with its R^2 (an SRC means little when R^2 is far from 1). DIR/sensitivity.csv has the
 * numbers; DIR/plots/tornado_TEST.KPI.png the bars, largest on top, and scatter_TEST.KPI.png
 * the KPI over every parameter, one panel each, the designs that meet every target in orange.
 * PLplot keeps global state and is not thread-safe: this runs in the main process only, one
 * stream per plot (plmkstrm ... plend1), each file checked for its IEND chunk afterwards. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <lapacke.h>
#include <plplot.h>

#include "output/output.h"
#include "output/plot.h"
#include "study/study.h"

int study_src(int n, int p, const double *x, const double *y, double *src, double *r2) {
  if (n < p + 2 || p < 1) return -1;
  double *a = malloc((size_t)n * (size_t)(p + 1) * sizeof *a), *b = malloc((size_t)n * sizeof *b);
  double *mx = calloc((size_t)p, sizeof *mx), *sx = calloc((size_t)p, sizeof *sx), my = 0.0, sy = 0.0;
  int rc = a && b && mx && sx ? 0 : -1;
  for (int i = 0; rc == 0 && i < n; i++) {
    my += y[i] / n;
    for (int j = 0; j < p; j++) mx[j] += x[(size_t)i * p + j] / n;
  }
  for (int i = 0; rc == 0 && i < n; i++) {
    sy += (y[i] - my) * (y[i] - my);
    for (int j = 0; j < p; j++) sx[j] += (x[(size_t)i * p + j] - mx[j]) * (x[(size_t)i * p + j] - mx[j]);
  }
  for (int j = 0; rc == 0 && j < p; j++)
    if (!(sx[j] > 0)) rc = -1;
  if (rc == 0 && !(sy > 0)) { /* the KPI does not change: no parameter moves it */
    for (int j = 0; j < p; j++) src[j] = 0.0;
    *r2 = 1.0;
    goto out;
  }
  for (int i = 0; rc == 0 && i < n; i++) { /* standardised columns and a constant, column-major */
    a[i] = 1.0;
    for (int j = 0; j < p; j++) a[(size_t)(j + 1) * n + i] = (x[(size_t)i * p + j] - mx[j]) / sqrt(sx[j]);
    b[i] = (y[i] - my) / sqrt(sy);
  }
  if (rc == 0 && LAPACKE_dgels(LAPACK_COL_MAJOR, 'N', n, p + 1, 1, a, n, b, n) != 0) rc = -1;
  if (rc == 0) {
    double res = 0.0;
    for (int i = p + 1; i < n; i++) res += b[i] * b[i]; /* dgels leaves the residual's rows below */
    *r2 = 1.0 - res;
    for (int j = 0; j < p; j++) src[j] = b[j + 1];
  }
out:
  free(a), free(b), free(mx), free(sx);
  return rc;
}

/* ---- PLplot ---- */

enum { C_BG, C_FG, C_GRID, C_LOW, C_HIGH, C_POINT, C_MET, NCOL };

static int png_complete(const char *path) {
  static const unsigned char iend[8] = {'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  unsigned char tail[8];
  FILE *f = fopen(path, "rb");
  int ok = f && fseek(f, -8, SEEK_END) == 0 && fread(tail, 1, 8, f) == 8 && memcmp(tail, iend, 8) == 0;
  if (f) fclose(f);
  return ok;
}

/* Starts a page in a new stream; *prev the caller's stream. 0, or -1 with err. */
static int page_begin(const char *path, int width, int height, PLINT *prev, char *err, size_t errlen) {
  FILE *probe = fopen(path, "wb"); /* PLplot exits the process when it cannot open the file */
  if (!probe || fclose(probe) != 0) {
    snprintf(err, errlen, "%s: cannot write: %s", path, strerror(errno));
    return -1;
  }
  PLINT strm;
  plgstrm(prev);
  plmkstrm(&strm);
  if (strm < 0) {
    snprintf(err, errlen, "plot: no free PLplot stream");
    return -1;
  }
  plsdev("pngcairo");
  plsfnam(path);
  plspage(0.0, 0.0, width, height, 0, 0);
  plscmap0n(NCOL);
  plscol0(C_BG, 255, 255, 255);
  plscol0(C_FG, 0, 0, 0);
  plscol0(C_GRID, 215, 215, 215);
  plscol0(C_LOW, 0, 114, 178);    /* Okabe-Ito blue */
  plscol0(C_HIGH, 213, 94, 0);    /* vermillion */
  plscol0(C_POINT, 0, 114, 178);
  plscol0(C_MET, 230, 159, 0);    /* orange */
  plinit();
  pladv(0);
  plschr(3.2, 1.0);
  plsfont(PL_FCI_SANS, PL_FCI_UPRIGHT, PL_FCI_MEDIUM);
  plsxax(6, 0);
  plsyax(6, 0);
  return 0;
}

static int page_end(const char *path, PLINT prev, char *err, size_t errlen) {
  plend1();
  plsstrm(prev);
  if (png_complete(path)) return 0;
  snprintf(err, errlen, "%s: write failed (the PNG has no IEND chunk)", path);
  remove(path);
  return PLOT_WRITE_FAILED;
}

static void frame(const char *xopt, const char *yopt) {
  plcol0(C_GRID);
  plbox("g", 0.0, 0, "", 0.0, 0);
  plcol0(C_FG);
  plbox(xopt, 0.0, 0, yopt, 0.0, 0);
}

static void bar(double x0, double x1, double y0, double y1, int colour) {
  PLFLT px[4] = {x0, x1, x1, x0}, py[4] = {y0, y0, y1, y1};
  plcol0(colour);
  plfill(4, px, py);
}

typedef struct {
  char name[STUDY_NAME];
  double lo, hi; /* OAT: the effects at the low and high end; SRC: lo = 0, hi = the SRC */
} Bar;

static int by_size(const void *a, const void *b) {
  const Bar *p = a, *q = b;
  const double sp = fmax(fabs(p->lo), fabs(p->hi)), sq = fmax(fabs(q->lo), fabs(q->hi));
  return sp < sq ? -1 : sp > sq ? 1 : strcmp(q->name, p->name); /* ascending: the largest is drawn on top */
}

static int tornado(const char *path, const char *title, const char *xlabel, Bar *bars, int n, int oat, char *err,
                   size_t errlen) {
  PLINT prev;
  qsort(bars, (size_t)n, sizeof *bars, by_size);
  double lo = 0.0, hi = 0.0;
  for (int i = 0; i < n; i++) lo = fmin(lo, fmin(bars[i].lo, bars[i].hi)), hi = fmax(hi, fmax(bars[i].lo, bars[i].hi));
  if (!(hi > lo)) lo = -1.0, hi = 1.0;
  const double pad = 0.08 * (hi - lo);
  if (page_begin(path, 1280, 160 + 44 * (n < 6 ? 6 : n), &prev, err, errlen)) return -1;
  plvpor(0.22, 0.96, 0.14, 0.86);
  plwind(lo - pad, hi + pad, 0.0, n);
  frame("bcnst", "bc");
  for (int i = 0; i < n; i++) {
    if (oat) {
      bar(0.0, bars[i].lo, i + 0.2, i + 0.8, C_LOW);
      bar(0.0, bars[i].hi, i + 0.2, i + 0.8, C_HIGH);
    } else {
      bar(0.0, bars[i].hi, i + 0.2, i + 0.8, bars[i].hi < 0 ? C_LOW : C_HIGH);
    }
    plcol0(C_FG);
    plmtex("lv", 0.8, (i + 0.5) / n, 1.0, bars[i].name);
  }
  PLFLT zx[2] = {0.0, 0.0}, zy[2] = {0.0, (double)n};
  plcol0(C_FG);
  plline(2, zx, zy);
  plmtex("b", 3.0, 0.5, 0.5, xlabel);
  plmtex("t", 2.4, 0.5, 0.5, title);
  plmtex("t", 0.8, 0.5, 0.5,
         oat ? "blue: parameter at the low end, vermillion: at the high end (others at the base)"
             : "standardised regression coefficients (blue negative, vermillion positive)");
  return page_end(path, prev, err, errlen);
}

/* The KPI over each parameter, one panel per parameter; met[i]: design i meets the targets. */
static int scatter(const char *path, const char *title, const char *ylabel, const Study *st, const double *x,
                   const double *y, const int *met, int n, char *err, size_t errlen) {
  PLINT prev;
  const int p = st->nparam, cols = (int)ceil(sqrt((double)p)), rows = (p + cols - 1) / cols;
  double ylo = HUGE_VAL, yhi = -HUGE_VAL;
  for (int i = 0; i < n; i++) ylo = fmin(ylo, y[i]), yhi = fmax(yhi, y[i]);
  if (!(yhi > ylo)) ylo -= 1.0 + fabs(ylo) * 1e-3, yhi += 1.0 + fabs(yhi) * 1e-3;
  const double ypad = 0.06 * (yhi - ylo);
  if (page_begin(path, 1280, 140 + 300 * rows, &prev, err, errlen)) return -1;
  double *px = malloc((size_t)(n ? n : 1) * sizeof *px), *py = malloc((size_t)(n ? n : 1) * sizeof *py);
  for (int j = 0; px && py && j < p; j++) {
    const StudyParam *q = &st->param[j];
    const int r = j / cols, c = j % cols;
    const double w = 0.9 / cols, h = 0.82 / rows;
    const double x0 = 0.08 + c * w, y1 = 0.88 - r * h;
    plvpor(x0 + 0.06 * w, x0 + 0.94 * w, y1 - 0.80 * h, y1 - 0.08 * h);
    const double pad = 0.05 * (q->hi - q->lo);
    plwind(q->lo - pad, q->hi + pad, ylo - ypad, yhi + ypad);
    plcol0(C_GRID);
    plbox("g", 0.0, 0, "g", 0.0, 0);
    plcol0(C_FG);
    plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
    char label[STUDY_NAME + 24];
    snprintf(label, sizeof label, q->unit[0] ? "%s [%s]" : "%s", q->name, q->unit);
    plmtex("b", 3.0, 0.5, 0.5, label);
    if (c == 0) plmtex("l", 5.6, 0.5, 0.5, ylabel);
    for (int pass = 0; pass < 2; pass++) { /* the designs that meet the targets on top */
      int k = 0;
      for (int i = 0; i < n; i++)
        if (!!met[i] == pass) px[k] = x[(size_t)i * p + j], py[k] = y[i], k++;
      plcol0(pass ? C_MET : C_POINT);
      plschr(0.0, pass ? 1.3 : 0.9);
      if (k) plstring(k, px, py, "#(728)");
      plschr(0.0, 1.0);
    }
  }
  free(px), free(py);
  plvpor(0.0, 1.0, 0.0, 1.0);
  plwind(0.0, 1.0, 0.0, 1.0);
  plcol0(C_FG);
  plmtex("t", -1.6, 0.5, 0.5, title);
  if (st->ntarget) {
    plcol0(C_MET);
    plmtex("t", -3.2, 0.5, 0.5, "orange: designs that meet every target");
  }
  return page_end(path, prev, err, errlen);
}

int study_plot_fe(const char *path, const char *title, int n, char names[][STUDY_KPI_NAME], const double *const beam[2],
                  const double *const shell[2], char *err, size_t errlen) {
  PLINT prev;
  double lo = 0.0, hi = 0.0, diff[2][STUDY_KPI_MAX];
  const int designs = beam[1] && shell[1] ? 2 : 1;
  for (int d = 0; d < designs; d++)
    for (int i = 0; i < n && i < STUDY_KPI_MAX; i++) {
      diff[d][i] = 100.0 * (beam[d][i] / shell[d][i] - 1.0);
      if (isfinite(diff[d][i])) lo = fmin(lo, diff[d][i]), hi = fmax(hi, diff[d][i]);
    }
  if (!(hi > lo)) lo = -1.0, hi = 1.0;
  const double pad = 0.08 * (hi - lo);
  if (page_begin(path, 1280, 160 + 56 * (n < 5 ? 5 : n), &prev, err, errlen)) return -1;
  plvpor(0.28, 0.70, 0.14, 0.86);
  plwind(lo - pad, hi + pad, 0.0, n);
  frame("bcnst", "bc");
  for (int i = 0; i < n && i < STUDY_KPI_MAX; i++) {
    const int k = n - 1 - i; /* the first KPI on top */
    for (int d = 0; d < designs; d++) {
      const double y0 = d ? i + 0.15 : i + 0.52, y1 = d ? i + 0.48 : i + 0.85;
      char text[160];
      if (isfinite(diff[d][k])) bar(0.0, diff[d][k], y0, y1, d ? C_HIGH : C_LOW);
      /* the numbers beside the bars: the beam model's KPI, the shells', the difference */
      snprintf(text, sizeof text, "%s %.6g / %.6g (%+.2f %%)", d ? "best" : "base", beam[d][k], shell[d][k], diff[d][k]);
      plcol0(d ? C_HIGH : C_LOW);
      plmtex("rv", 1.0, 0.5 * (y0 + y1) / n, 0.0, text);
    }
    plcol0(C_FG);
    plmtex("lv", 0.8, (i + 0.5) / n, 1.0, names[k]);
  }
  PLFLT zx[2] = {0.0, 0.0}, zy[2] = {0.0, (double)n};
  plcol0(C_FG);
  plline(2, zx, zy);
  plmtex("b", 3.0, 0.5, 0.5, "beam model against CalculiX's shells [%]");
  plmtex("t", 2.4, 0.5, 0.5, title);
  plmtex("t", 0.8, 0.5, 0.5,
         designs == 2 ? "blue: the base design, vermillion: the best design; right: beam / shells (difference)"
                      : "the base design; right: beam / shells (difference)");
  return page_end(path, prev, err, errlen);
}

/* ---- per KPI ---- */

static int wanted(const Study *st, const char *test, const char *kpi) {
  if (st->nplot == 0) return 1;
  char name[STUDY_NAME + STUDY_KPI_NAME + 2];
  snprintf(name, sizeof name, "%s.%s", test, kpi);
  for (int i = 0; i < st->nplot; i++)
    if (!strcmp(st->plot[i], name)) return 1;
  return 0;
}

typedef struct {
  const char *dir;
  const Study *st;
  const DesignResult *res;
  int n;
  FILE *csv;
  double *x, *y;
  int *met;
  Bar *bars;
} Work;

static int one_kpi(Work *w, int t, const StudyKpi *k, char *err, size_t errlen) {
  const Study *st = w->st;
  const int p = st->nparam;
  char name[STUDY_NAME + STUDY_KPI_NAME + 2], title[256], label[128], change[160];
  snprintf(name, sizeof name, "%s.%s", st->test[t].name, k->name);
  snprintf(label, sizeof label, "%s [%s]", k->name, k->unit);
  snprintf(change, sizeof change, "change of %s [%s]", k->name, k->unit);
  int m = 0;
  for (int d = 0; d < w->n; d++) {
    const double v = study_kpi_value(&w->res[d].test[t], k->name);
    if (!w->res[d].done || !isfinite(v)) continue;
    memcpy(w->x + (size_t)m * p, st->x + (size_t)d * p, (size_t)p * sizeof *w->x);
    w->y[m] = v;
    w->met[m] = study_targets_met(st, w->res[d].test) == 1;
    m++;
  }
  const int oat = st->doe == DOE_ONE_AT_A_TIME;
  int nbar = 0;
  if (oat) {
    const double base = w->res[0].done ? study_kpi_value(&w->res[0].test[t], k->name) : NAN;
    for (int j = 0; j < p && isfinite(base); j++) {
      const double lo = w->res[1 + 2 * j].done ? study_kpi_value(&w->res[1 + 2 * j].test[t], k->name) : NAN;
      const double hi = w->res[2 + 2 * j].done ? study_kpi_value(&w->res[2 + 2 * j].test[t], k->name) : NAN;
      fprintf(w->csv, "%s,%s,%s,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", name, k->unit, st->param[j].name, st->param[j].lo,
              st->param[j].hi, base, lo, hi, lo - base, hi - base);
      if (!isfinite(lo) || !isfinite(hi)) continue;
      snprintf(w->bars[nbar].name, STUDY_NAME, "%s", st->param[j].name);
      w->bars[nbar].lo = lo - base, w->bars[nbar].hi = hi - base;
      nbar++;
    }
    snprintf(title, sizeof title, "%s: %s, one at a time about the base (%.6g %s)", st->name, name, base, k->unit);
  } else {
    double *src = calloc((size_t)p, sizeof *src), r2 = NAN;
    const int ok = src && study_src(m, p, w->x, w->y, src, &r2) == 0;
    for (int j = 0; ok && j < p; j++) {
      fprintf(w->csv, "%s,%s,%s,%.10g,%.10g,%d\n", name, k->unit, st->param[j].name, src[j], r2, m);
      snprintf(w->bars[nbar].name, STUDY_NAME, "%s", st->param[j].name);
      w->bars[nbar].lo = 0.0, w->bars[nbar].hi = src[j];
      nbar++;
    }
    free(src);
    snprintf(title, sizeof title, "%s: %s, %d designs, R#u2#d = %.4f", st->name, name, m, r2);
  }
  if (!wanted(st, st->test[t].name, k->name)) return 0;
  char file[STUDY_NAME + STUDY_KPI_NAME + 32], *path = NULL;
  int rc = 0;
  if (nbar > 0) {
    snprintf(file, sizeof file, "plots/tornado_%s.png", name);
    path = output_join(w->dir, file);
    rc = path ? tornado(path, title, oat ? change : "standardised regression coefficient", w->bars, nbar, oat, err, errlen) : -1;
    free(path);
  }
  if (rc == 0 && m > 0) {
    snprintf(file, sizeof file, "plots/scatter_%s.png", name);
    snprintf(title, sizeof title, "%s: %s over the parameters, %d designs", st->name, name, m);
    path = output_join(w->dir, file);
    rc = path ? scatter(path, title, label, st, w->x, w->y, w->met, m, err, errlen) : -1;
    free(path);
  }
  return rc;
}

int study_sensitivity(const char *dir, const Study *st, const DesignResult *res, int n, const KpiColumns *cols,
                      char *err, size_t errlen) {
  Work w = {dir, st, res, n, NULL, malloc((size_t)n * (size_t)(st->nparam + 1) * sizeof(double)),
            malloc((size_t)n * sizeof(double)), malloc((size_t)n * sizeof(int)), calloc((size_t)st->nparam + 1, sizeof(Bar))};
  char *plots = output_join(dir, "plots"), *path = output_join(dir, "sensitivity.csv"), *tmp = NULL;
  int rc = w.x && w.y && w.met && w.bars && plots && path ? 0 : -1;
  if (rc) snprintf(err, errlen, "out of memory");
  if (rc == 0 && mkdir(plots, 0777) && errno != EEXIST) rc = -1, snprintf(err, errlen, "%s: cannot create: %s", plots, strerror(errno));
  if (rc == 0) {
    tmp = malloc(strlen(path) + 5);
    if (tmp) sprintf(tmp, "%s.tmp", path);
    w.csv = tmp ? fopen(tmp, "w") : NULL;
    if (!w.csv) rc = -1, snprintf(err, errlen, "%s: cannot write", path);
  }
  if (rc == 0)
    fputs(st->doe == DOE_ONE_AT_A_TIME ? "kpi,unit,parameter,low,high,kpi_base,kpi_low,kpi_high,effect_low,effect_high\n"
                                       : "kpi,unit,parameter,src,r2,designs\n",
          w.csv);
  for (int t = 0; rc == 0 && t < st->ntest; t++)
    for (int k = 0; rc == 0 && k < cols->nkpi[t]; k++) rc = one_kpi(&w, t, &cols->kpi[t][k], err, errlen);
  if (w.csv) {
    char werr[512];
    const int closed = output_fclose(w.csv, tmp, werr, sizeof werr);
    if (rc == 0 && closed) rc = -1, snprintf(err, errlen, "%s", werr);
    if (rc == 0 && rename(tmp, path)) rc = -1, snprintf(err, errlen, "%s: cannot rename: %s", tmp, strerror(errno));
    if (rc) remove(tmp);
  }
  free(w.x), free(w.y), free(w.met), free(w.bars), free(plots), free(path), free(tmp);
  return rc;
}
