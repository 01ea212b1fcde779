/* study_report.c (report): DIR/report.html of a design study, from the study's own files
 * (study.json, results.csv, sensitivity.csv, fe.csv, plots/): the counts, what was varied
 * and aimed at, every KPI's range over the designs, the first rows of results.csv, the found
 * design of the optimisation, the sensitivities with their tornado and scatter plots. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <glib.h>
#include <jansson.h>

#include "report/embed.h"
#include "report/html.h"
#include "report/read.h"
#include "report/report.h"
#include "util/number.h"

#define FIRST_ROWS 20 /* rows of results.csv shown in full */

static const char *num(json_t *o, const char *key, char *buf, size_t size) { return report_num(report_jnum(o, key), buf, size); }

/* The status of the study: complete (every design has its results, every test ok),
 * complete_with_failures, or incomplete (designs missing: shards not merged, an interruption). */
static const char *study_status(json_t *counts) {
  const double designs = report_jnum(counts, "designs"), complete = report_jnum(counts, "complete"),
               ok = report_jnum(counts, "all_tests_ok");
  if (!(complete == designs)) return "incomplete";
  return ok == designs ? "complete" : "complete_with_failures";
}

static void verdict(json_t *s, char *buf, size_t size) {
  json_t *c = json_object_get(s, "counts"), *opt = json_object_get(s, "optimise");
  char a[40], b[40], d[40];
  snprintf(buf, size, "%s of %s designs complete, %s with every test ok", num(c, "complete", a, sizeof a),
           num(c, "designs", b, sizeof b), num(c, "all_tests_ok", d, sizeof d));
  if (json_array_size(json_object_get(s, "targets")))
    snprintf(buf + strlen(buf), size - strlen(buf), ", %s meet the targets", num(c, "met_targets", a, sizeof a));
  if (json_is_object(opt))
    snprintf(buf + strlen(buf), size - strlen(buf), "; the optimiser (%s, %s evaluations, %s) found a design that %s the targets",
             report_jstr(opt, "algorithm"), num(opt, "evaluations", a, sizeof a), report_jstr(opt, "result"),
             json_is_true(json_object_get(opt, "targets_met")) ? "meets" : "does not meet");
  snprintf(buf + strlen(buf), size - strlen(buf), ".");
}

/* "value ± tol" or "min ≤ … ≤ max" of a target. */
static const char *target_text(json_t *t, char *buf, size_t size) {
  char a[40], b[40];
  if (json_object_get(t, "value"))
    snprintf(buf, size, "%s \xc2\xb1 %s", num(t, "value", a, sizeof a), num(t, "tolerance", b, sizeof b));
  else if (json_is_number(json_object_get(t, "min")) && json_is_number(json_object_get(t, "max")))
    snprintf(buf, size, "%s to %s", num(t, "min", a, sizeof a), num(t, "max", b, sizeof b));
  else if (json_is_number(json_object_get(t, "max")))
    snprintf(buf, size, "at most %s", num(t, "max", a, sizeof a));
  else
    snprintf(buf, size, "at least %s", num(t, "min", a, sizeof a));
  return buf;
}

static void study_section(ReportPage *p, ReportNav *nav, json_t *s) {
  xmlNodePtr sec = report_nav_section(p, nav, "study", "Study");
  xmlNodePtr dl = report_pairs(sec);
  report_pair(dl, "study", report_jstr(s, "study"));
  report_pair(dl, "file", report_jstr(s, "file"));
  json_t *sets = json_object_get(s, "command_line_sets"), *design = json_object_get(s, "design");
  report_el_text(dl, "dt", NULL, "overrides (--set)");
  xmlNodePtr dd = report_el(dl, "dd", NULL);
  if (json_array_size(sets) == 0) report_text(dd, "none");
  for (size_t i = 0; i < json_array_size(sets); i++)
    report_el_text(dd, "code", NULL, json_string_value(json_array_get(sets, i))), report_text(dd, i + 1 < json_array_size(sets) ? ", " : "");
  char a[40], b[40], line[200];
  const char *type = report_jstr(design, "type");
  if (!strcmp(type, "full_factorial")) snprintf(line, sizeof line, "full factorial, %s levels", num(design, "levels", a, sizeof a));
  else if (!strcmp(type, "latin_hypercube"))
    snprintf(line, sizeof line, "latin hypercube, %s samples, seed %s", num(design, "samples", a, sizeof a), num(design, "seed", b, sizeof b));
  else if (!strcmp(type, "csv")) snprintf(line, sizeof line, "designs from %.150s", report_jstr(design, "file"));
  else if (!strcmp(type, "one_at_a_time")) snprintf(line, sizeof line, "one at a time (the base, then each parameter low and high)");
  else snprintf(line, sizeof line, "%.150s", type);
  report_pair(dl, "design of experiments", line);
  json_t *c = json_object_get(s, "counts"), *t = json_object_get(c, "tests");
  report_pair(dl, "designs", report_textf_buf(line, sizeof line, "%s designs, %s complete (%s evaluated by this command, %s resumed from the journal)",
                                               num(c, "designs", a, sizeof a), num(c, "complete", b, sizeof b),
                                               report_num(report_jnum(s, "evaluated_now"), (char[40]){0}, 40),
                                               report_num(report_jnum(s, "resumed"), (char[40]){0}, 40)));
  report_pair(dl, "tests run", report_textf_buf(line, sizeof line, "%s ok, %s not settled, %s failed, %s invalid", num(t, "ok", a, sizeof a),
                                                 num(t, "not_settled", b, sizeof b), report_num(report_jnum(t, "failed"), (char[40]){0}, 40),
                                                 report_num(report_jnum(t, "invalid"), (char[40]){0}, 40)));
  report_pair(dl, "engine", report_jstr(json_object_get(s, "engine"), "type"));

  json_t *tests = json_object_get(s, "tests");
  static const char *const th[] = {"test", "rig file"};
  xmlNodePtr tb = report_table(p, sec, NULL, "the tests every design runs", 2, th);
  for (size_t i = 0; i < json_array_size(tests); i++) {
    xmlNodePtr tr = report_row(tb);
    report_cell(tr, report_jstr(json_array_get(tests, i), "name"));
    report_el_text(report_cell(tr, NULL), "code", NULL, report_jstr(json_array_get(tests, i), "rig"));
  }
  json_t *params = json_object_get(s, "parameters");
  static const char *const ph[] = {"parameter", "unit", "base", "low", "high", "sets"};
  tb = report_table(p, sec, NULL, "the parameters varied (base: the value in the rig files as they are)", 6, ph);
  for (size_t i = 0; i < json_array_size(params); i++) {
    json_t *q = json_array_get(params, i), *paths = json_object_get(q, "paths");
    xmlNodePtr tr = report_row(tb);
    report_cell(tr, report_jstr(q, "name"));
    report_cell(tr, report_jstr(q, "unit"));
    report_cell_num(tr, num(q, "base", a, sizeof a));
    report_cell_num(tr, num(q, "low", a, sizeof a));
    report_cell_num(tr, num(q, "high", a, sizeof a));
    xmlNodePtr td = report_cell(tr, NULL);
    for (size_t k = 0; k < json_array_size(paths); k++)
      report_el_text(td, "code", NULL, json_string_value(json_array_get(paths, k))), report_text(td, k + 1 < json_array_size(paths) ? ", " : "");
  }
  json_t *targets = json_object_get(s, "targets");
  if (json_array_size(targets) == 0) return;
  static const char *const gh[] = {"target KPI", "aim"};
  tb = report_table(p, sec, NULL, "the targets (a design meets them when every one holds)", 2, gh);
  for (size_t i = 0; i < json_array_size(targets); i++) {
    xmlNodePtr tr = report_row(tb);
    report_el_text(report_cell(tr, NULL), "code", NULL, report_jstr(json_array_get(targets, i), "kpi"));
    report_cell(tr, target_text(json_array_get(targets, i), line, sizeof line));
  }
}

/* Whether header cell h of results.csv is a KPI column ("TEST.kpi [unit]"), with its name. */
static int kpi_column(const char *h) {
  const char *dot = strchr(h, '.');
  return dot && strchr(h, '[') && strncmp(dot, ".status", 7) && strncmp(dot, ".message", 8);
}

/* Whether header cell h is one of the targets' KPIs. */
static int targeted(json_t *s, const char *h) {
  json_t *targets = json_object_get(s, "targets");
  for (size_t i = 0; i < json_array_size(targets); i++) {
    const char *k = report_jstr(json_array_get(targets, i), "kpi");
    const size_t n = strlen(k);
    if (!strncmp(h, k, n) && (h[n] == ' ' || h[n] == '\0')) return 1;
  }
  return 0;
}

static void results_section(ReportPage *p, ReportNav *nav, json_t *s, const ReportCsv *t) {
  xmlNodePtr sec = report_nav_section(p, nav, "results", "Results");
  if (t->nrow < 2) {
    report_el_text(sec, "p", "muted", "results.csv has no design.");
    return;
  }
  const int ncol = t->ncell[0];
  static const char *const sh[] = {"KPI", "unit", "minimum", "maximum", "designs with a value"};
  xmlNodePtr tb = report_table(p, sec, "kpi", "every KPI of results.csv over the designs (a failed test has no value)", 5, sh);
  for (int c = 0; c < ncol; c++) {
    const char *h = t->cell[0][c];
    if (!kpi_column(h)) continue;
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    int n = 0;
    for (int r = 1; r < t->nrow; r++) {
      double v;
      if (number_parse(report_csv_cell(t, r, c), &v) == 0 && isfinite(v)) lo = fmin(lo, v), hi = fmax(hi, v), n++;
    }
    char name[160], unit[48], a[40];
    const char *open = strrchr(h, '[');
    snprintf(name, sizeof name, "%.*s", (int)(open - h > 1 ? open - h - 1 : 0), h);
    snprintf(unit, sizeof unit, "%.*s", (int)strlen(open + 1) - 1 > 0 ? (int)strlen(open + 1) - 1 : 0, open + 1);
    xmlNodePtr tr = report_row(tb);
    report_el_text(report_cell(tr, NULL), "code", NULL, name);
    report_cell(tr, unit);
    report_cell_num(tr, n ? report_num(lo, a, sizeof a) : "-");
    report_cell_num(tr, n ? report_num(hi, a, sizeof a) : "-");
    report_cell_num(tr, report_textf_buf(a, sizeof a, "%d of %d", n, t->nrow - 1));
  }
  /* The first rows: the id, the parameters, the targets, each test's status and the targeted
   * KPIs (all KPIs would not fit a page: they are in results.csv and in the table above). */
  const int nparam = (int)json_array_size(json_object_get(s, "parameters"));
  if (ncol <= 0) return;
  int *cols = calloc((size_t)ncol, sizeof *cols), n = 0;
  if (!cols) return;
  for (int c = 0; c < ncol; c++) {
    const char *h = t->cell[0][c], *dot = strchr(h, '.');
    if (c <= nparam || !strcmp(h, "targets") || (dot && !strcmp(dot, ".status")) || targeted(s, h)) cols[n++] = c;
  }
  const char **head = calloc((size_t)ncol, sizeof *head);
  for (int i = 0; head && i < n; i++) head[i] = t->cell[0][cols[i]];
  const int rows = t->nrow - 1 < FIRST_ROWS ? t->nrow - 1 : FIRST_ROWS;
  char cap[240];
  const int aims = json_array_size(json_object_get(s, "targets")) > 0;
  snprintf(cap, sizeof cap, "results.csv, %s%d designs: parameters, %seach test's status%s", rows < t->nrow - 1 ? "the first " : "all ",
           rows, aims ? "targets, " : "", aims ? " and the targeted KPIs" : "");
  tb = head ? report_table(p, sec, NULL, cap, n, head) : NULL;
  for (int r = 1; tb && r <= rows; r++) {
    xmlNodePtr tr = report_row(tb);
    for (int i = 0; i < n; i++) {
      const char *v = report_csv_cell(t, r, cols[i]);
      double x;
      char a[40];
      if (number_parse(v, &x) == 0) report_cell_num(tr, report_num(x, a, sizeof a));
      else {
        xmlNodePtr td = report_cell(tr, v);
        if (!strcmp(v, "ok") || !strcmp(v, "met")) report_attr(td, "class", "pass");
        else if (v[0] && strcmp(v, "missed")) report_attr(td, "class", "fail");
      }
    }
  }
  if (rows < t->nrow - 1)
    report_textf(report_el(sec, "p", "muted"), "%d more designs in results.csv; their ranges are in Table %d.", t->nrow - 1 - rows,
                 p->ntable - 1);
  free(head);
  free(cols);
}

static void optimise_section(ReportPage *p, ReportNav *nav, json_t *s) {
  json_t *opt = json_object_get(s, "optimise");
  if (!json_is_object(opt)) return;
  xmlNodePtr sec = report_nav_section(p, nav, "found", "Found design");
  char a[40], b[40];
  xmlNodePtr dl = report_pairs(sec);
  report_pair(dl, "optimiser", report_textf_buf((char[200]){0}, 200, "%s (NLopt), %s of at most %s evaluations, stopped: %s",
                                                 report_jstr(opt, "algorithm"), num(opt, "evaluations", a, sizeof a),
                                                 num(opt, "max_evaluations", b, sizeof b), report_jstr(opt, "result")));
  report_pair(dl, "objective", num(opt, "objective", a, sizeof a));
  report_pair(dl, "targets", json_is_true(json_object_get(opt, "targets_met")) ? "met" : "not met");
  json_t *start = json_object_get(opt, "start"), *best = json_object_get(opt, "best"), *params = json_object_get(s, "parameters");
  static const char *const ph[] = {"parameter", "unit", "base", "start", "found"};
  xmlNodePtr tb = report_table(p, sec, "kpi", "the found design's parameters", 5, ph);
  for (size_t i = 0; i < json_array_size(params); i++) {
    json_t *q = json_array_get(params, i);
    const char *name = report_jstr(q, "name");
    if (!json_object_get(best, name)) continue;
    xmlNodePtr tr = report_row(tb);
    report_cell(tr, name);
    report_cell(tr, report_jstr(q, "unit"));
    report_cell_num(tr, num(q, "base", a, sizeof a));
    report_cell_num(tr, num(start, name, a, sizeof a));
    report_cell_num(tr, num(best, name, a, sizeof a));
  }
  json_t *kpis = json_object_get(opt, "best_kpis"), *targets = json_object_get(s, "targets");
  if (json_object_size(kpis)) {
    static const char *const kh[] = {"KPI", "found", "aim", "check"};
    tb = report_table(p, sec, NULL, "the found design's KPIs against the targets", 4, kh);
    const char *k;
    json_t *v;
    json_object_foreach(kpis, k, v) {
      xmlNodePtr tr = report_row(tb);
      report_el_text(report_cell(tr, NULL), "code", NULL, k);
      report_cell_num(tr, report_num(json_is_number(v) ? json_number_value(v) : NAN, a, sizeof a));
      json_t *t = NULL;
      for (size_t i = 0; i < json_array_size(targets); i++)
        if (!strcmp(report_jstr(json_array_get(targets, i), "kpi"), k)) t = json_array_get(targets, i);
      char aim[120];
      report_cell(tr, t ? target_text(t, aim, sizeof aim) : "");
      int met = 0;
      if (t && json_is_number(v)) {
        const double x = json_number_value(v);
        if (json_object_get(t, "value")) met = fabs(x - report_jnum(t, "value")) <= report_jnum(t, "tolerance");
        else met = !(x < report_jnum(t, "min")) && !(x > report_jnum(t, "max")); /* NaN bound: none */
      }
      if (t) report_attr(report_cell(tr, met ? "met" : "MISSED"), "class", met ? "pass" : "fail");
      else report_cell(tr, "");
    }
  }
  json_t *runs = json_object_get(opt, "best_runs");
  if (json_array_size(runs)) {
    static const char *const rh[] = {"test", "rig file", "run directory (its report.html)", "exit status"};
    tb = report_table(p, sec, NULL, "the found design's rig files, run by ctbarig run", 4, rh);
    for (size_t i = 0; i < json_array_size(runs); i++) {
      json_t *r = json_array_get(runs, i);
      xmlNodePtr tr = report_row(tb);
      report_cell(tr, report_jstr(r, "test"));
      report_el_text(report_cell(tr, NULL), "code", NULL, report_jstr(r, "rig"));
      report_el_text(report_cell(tr, NULL), "code", NULL, report_jstr(r, "run"));
      report_cell_num(tr, num(r, "exit", a, sizeof a));
    }
  }
}

/* A CSV file of the study (sensitivity.csv, fe.csv) as a table, numbers as numbers. */
static void csv_table(ReportPage *p, xmlNodePtr sec, const ReportCsv *t, const char *caption) {
  if (t->nrow < 1) return;
  xmlNodePtr tb = report_table(p, sec, NULL, caption, t->ncell[0], (const char *const *)t->cell[0]);
  for (int r = 1; r < t->nrow; r++) {
    xmlNodePtr tr = report_row(tb);
    for (int c = 0; c < t->ncell[0]; c++) {
      const char *v = report_csv_cell(t, r, c);
      double x;
      char a[40];
      if (number_parse(v, &x) == 0) report_cell_num(tr, report_num(x, a, sizeof a));
      else report_cell(tr, v);
    }
  }
}

/* Figures plots/PREFIX*.png, one a row, or two (pair): 0, or -1 with err. */
static int png_figures(ReportPage *p, xmlNodePtr sec, const char *dir, const char *prefix, const char *what, int pair, char *err,
                       size_t errlen) {
  char *plots = g_build_filename(dir, "plots", NULL), **names = NULL;
  const int n = report_list(plots, prefix, ".png", &names);
  xmlNodePtr grid = n ? report_el(sec, "div", pair ? "grid2" : NULL) : NULL;
  int rc = 0;
  for (int i = 0; rc == 0 && i < n; i++) {
    char *path = g_build_filename(plots, names[i], NULL);
    char *kpi = g_strndup(names[i] + strlen(prefix), strlen(names[i]) - strlen(prefix) - 4);
    char *alt = g_strdup_printf("%s %s", what, kpi), *cap = g_strdup_printf("%s of %s (plots/%s).", what, kpi, names[i]);
    xmlNodePtr fig = report_figure(p, grid);
    rc = report_png(fig, path, alt, err, errlen);
    report_figure_caption(p, fig, cap);
    g_free(path), g_free(kpi), g_free(alt), g_free(cap);
  }
  report_list_free(names, n);
  g_free(plots);
  return rc;
}

static int sensitivity_section(ReportPage *p, ReportNav *nav, const char *dir, char *err, size_t errlen) {
  if (!report_exists(dir, "sensitivity.csv")) return 0;
  ReportCsv t;
  if (report_read_csv(dir, "sensitivity.csv", &t, err, errlen)) return -1;
  xmlNodePtr sec = report_nav_section(p, nav, "sensitivity", "Sensitivities");
  csv_table(p, sec, &t,
            report_csv_column(&t, "src") >= 0
                ? "sensitivity.csv: src is the standardised regression coefficient of the KPI on the parameter (its "
                  "change in standard deviations per standard deviation of the parameter), r2 the regression's R\xc2\xb2"
                : "sensitivity.csv, one at a time: the KPI at the parameter's low and high values and its effect, the change "
                  "from the base in the KPI's unit");
  report_csv_free(&t);
  report_el_text(sec, "h3", NULL, "Tornado charts");
  if (png_figures(p, sec, dir, "tornado_", "tornado chart", 0, err, errlen)) return -1;
  report_el_text(sec, "h3", NULL, "Scatter plots");
  return png_figures(p, sec, dir, "scatter_", "scatter plot", 1, err, errlen);
}

static int fe_section(ReportPage *p, ReportNav *nav, const char *dir, char *err, size_t errlen) {
  if (!report_exists(dir, "fe.csv")) return 0;
  ReportCsv t;
  if (report_read_csv(dir, "fe.csv", &t, err, errlen)) return -1;
  xmlNodePtr sec = report_nav_section(p, nav, "fe", "CalculiX check");
  csv_table(p, sec, &t, "fe.csv: the beam model's KPIs beside CalculiX's shells");
  report_csv_free(&t);
  return png_figures(p, sec, dir, "fe_", "CalculiX check", 0, err, errlen);
}

int report_study(const char *dir, char *err, size_t errlen) {
  json_t *s = report_read_json(dir, "study.json", err, errlen);
  if (!s) return -1;
  ReportCsv results;
  if (report_read_csv(dir, "results.csv", &results, err, errlen)) {
    json_decref(s);
    return -1;
  }
  char line[1400];
  verdict(s, line, sizeof line);
  ReportPage p;
  ReportNav nav;
  int rc = report_page_new(&p, report_jstr(s, "study"), "ctbarig study report", study_status(json_object_get(s, "counts")), line);
  if (rc) snprintf(err, errlen, "report.html: out of memory");
  if (rc == 0) {
    report_nav_init(&p, &nav);
    study_section(&p, &nav, s);
    results_section(&p, &nav, s, &results);
    optimise_section(&p, &nav, s);
    rc = sensitivity_section(&p, &nav, dir, err, errlen);
  }
  if (rc == 0) rc = fe_section(&p, &nav, dir, err, errlen);
  if (rc == 0) {
    report_footer(&p, "the files of this study directory: study.json, results.csv, sensitivity.csv, fe.csv and plots/ "
                      "(wall time and job count left out, so the same study gives the same page)");
    char *out = g_build_filename(dir, "report.html", NULL);
    rc = report_page_write(&p, out, err, errlen);
    g_free(out);
  }
  report_page_free(&p);
  report_csv_free(&results);
  json_decref(s);
  return rc;
}
