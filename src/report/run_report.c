/* run_report.c (report): DIR/report.html of one run, from the run's own files (see report.h):
 * the header with the status and what it means, the rig and its overrides, the KPI table,
 * the comparison with its overlays, the plots, the contact sheet, the model, the solver and
 * the warnings. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <glib.h>
#include <jansson.h>

#include "output/output.h"
#include "report/embed.h"
#include "report/html.h"
#include "report/report.h"
#include "report/read.h"

/* ---- the header: status and what it means ---- */

/* The first point that did not settle: "travel +23.4 mm: force residual 0.02", or "". */
static void unsettled_point(json_t *summary, char *buf, size_t size) {
  buf[0] = '\0';
  json_t *pts = json_object_get(json_object_get(summary, "settle"), "points");
  for (size_t i = 0; i < json_array_size(pts); i++) {
    json_t *pt = json_array_get(pts, i);
    if (json_is_true(json_object_get(pt, "settled"))) continue;
    char a[40], b[40];
    json_t *travel = json_object_get(pt, "travel_input_mm");
    if (travel) snprintf(buf, size, "point %zu of %zu (travel %s mm) ", i + 1, json_array_size(pts), report_num(json_number_value(travel), a, sizeof a));
    else snprintf(buf, size, "point %zu of %zu (load factor %s) ", i + 1, json_array_size(pts),
                  report_num(report_jnum(pt, "load_factor"), a, sizeof a));
    snprintf(buf + strlen(buf), size - strlen(buf), "has force residual %s", report_num(report_jnum(pt, "force_residual"), b, sizeof b));
    return;
  }
}

static void verdict(json_t *summary, json_t *cmp, char *buf, size_t size) {
  const char *status = report_jstr(summary, "status"), *msg = report_jstr(summary, "message");
  const size_t n = json_array_size(json_object_get(cmp, "checks"));
  const long failed = (long)json_integer_value(json_object_get(cmp, "failed"));
  if (!strcmp(status, "pass"))
    snprintf(buf, size, "The run settled and all %zu checks against its reference are within their tolerance.", n);
  else if (!strcmp(status, "fail"))
    snprintf(buf, size, "%ld of %zu checks against the reference are outside their tolerance (see Comparison).", failed, n);
  else if (!strcmp(status, "ok"))
    snprintf(buf, size, "The run settled and every KPI is a finite number measured in equilibrium. It was not "
                        "compared with a reference: its numbers are not verified.");
  else if (!strcmp(status, "not_settled")) {
    char pt[160] = "";
    if (!msg[0]) unsettled_point(summary, pt, sizeof pt); /* the message names the point when there is one */
    snprintf(buf, size, "Not settled: %s%s%s. Its numbers are not results.", msg[0] ? msg : "a point did not settle",
             pt[0] ? "; " : "", pt);
  } else if (!strcmp(status, "failed"))
    snprintf(buf, size, "Failed: %s. Its numbers are not results.", msg[0] ? msg : "no message");
  else if (!strcmp(status, "interrupted"))
    snprintf(buf, size, "Interrupted: %s. What it recorded is incomplete.", msg[0] ? msg : "the run was stopped");
  else
    snprintf(buf, size, "Status %s%s%s.", status, msg[0] ? ": " : "", msg);
}

/* ---- sections ---- */

static void rig_section(ReportPage *p, ReportNav *nav, json_t *s, const char *const *sets, int nset) {
  xmlNodePtr sec = report_nav_section(p, nav, "rig", "Rig");
  xmlNodePtr dl = report_pairs(sec);
  report_pair(dl, "rig", report_jstr(s, "rig"));
  report_pair(dl, "file", report_jstr(s, "file"));
  report_pair(dl, "test", report_jstr(json_object_get(s, "model"), "test"));
  report_el_text(dl, "dt", NULL, "overrides (--set)");
  xmlNodePtr dd = report_el(dl, "dd", NULL);
  if (nset == 0) report_text(dd, "none");
  for (int i = 0; i < nset; i++) report_el_text(dd, "code", NULL, sets[i]), report_text(dd, i + 1 < nset ? ", " : "");
  report_pair(dl, "file units", report_jstr(json_object_get(s, "units"), "files"));
}

/* The compare check of KPI `name` in compare.json, or NULL. */
static json_t *kpi_check(json_t *cmp, const char *name) {
  json_t *checks = json_object_get(cmp, "checks");
  for (size_t i = 0; i < json_array_size(checks); i++) {
    json_t *c = json_array_get(checks, i);
    if (!strcmp(report_jstr(c, "kind"), "kpi") && !strcmp(report_jstr(c, "name"), name)) return c;
  }
  return NULL;
}

static void kpi_section(ReportPage *p, ReportNav *nav, json_t *s, json_t *cmp) {
  xmlNodePtr sec = report_nav_section(p, nav, "results", "Key performance indicators");
  const char *status = report_jstr(s, "status");
  const int trusted = !strcmp(status, "ok") || !strcmp(status, "pass") || !strcmp(status, "fail");
  json_t *kpi = json_object_get(s, "kpi"), *units = json_object_get(json_object_get(s, "units"), "kpi");
  if (json_object_size(kpi) == 0) {
    report_el_text(sec, "p", "muted", "The run recorded no KPI.");
    return;
  }
  if (!trusted) report_el_text(sec, "p", "muted", "The run did not finish as a result: these numbers are what it had, not results.");
  static const char *const head[] = {"KPI", "value", "unit", "reference", "check"};
  xmlNodePtr tb = report_table(p, sec, "kpi",
                               cmp ? "the run's KPIs (summary.json) and, where the rig's reference has one, its value and the check"
                                   : "the run's KPIs (summary.json)",
                               cmp ? 5 : 3, head);
  const char *name;
  json_t *v;
  json_object_foreach(kpi, name, v) {
    char a[40], b[40];
    xmlNodePtr tr = report_row(tb);
    report_el_text(report_cell(tr, NULL), "code", NULL, name);
    report_cell_num(tr, report_num(json_is_number(v) ? json_number_value(v) : NAN, a, sizeof a));
    report_cell(tr, report_jstr(units, name));
    if (!cmp) continue;
    json_t *c = kpi_check(cmp, name);
    report_cell_num(tr, c ? report_num(report_jnum(c, "reference"), b, sizeof b) : "");
    xmlNodePtr td = report_cell(tr, c ? (json_is_true(json_object_get(c, "pass")) ? "pass" : "FAIL") : "");
    if (c) report_attr(td, "class", json_is_true(json_object_get(c, "pass")) ? "pass" : "fail");
  }
}

static int compare_section(ReportPage *p, ReportNav *nav, const char *dir, json_t *cmp, char *err, size_t errlen) {
  xmlNodePtr sec = report_nav_section(p, nav, "comparison", "Comparison with the reference");
  json_t *checks = json_object_get(cmp, "checks");
  const long failed = (long)json_integer_value(json_object_get(cmp, "failed"));
  xmlNodePtr para = report_el(sec, "p", NULL);
  report_el_text(para, "strong", failed ? "fail" : "pass", failed ? "FAIL" : "PASS");
  report_textf(para, ": %ld of %zu checks outside their tolerance; reference ", failed, json_array_size(checks));
  report_el_text(para, "code", NULL, report_jstr(cmp, "reference"));
  report_textf(para, ", curves over %s.", report_jstr(cmp, "x"));
  static const char *const head[] = {"check", "kind", "max error", "limit", "RMS error", "at x", "points", "overlap", "unit",
                                     "verdict"};
  xmlNodePtr tb = report_table(p, sec, NULL, "every check of compare/compare.json (errors in the check's unit; KPI checks compare one number)", 10, head);
  for (size_t i = 0; i < json_array_size(checks); i++) {
    json_t *c = json_array_get(checks, i);
    char a[40];
    const int kpi = !strcmp(report_jstr(c, "kind"), "kpi"), pass = json_is_true(json_object_get(c, "pass"));
    xmlNodePtr tr = report_row(tb);
    report_el_text(report_cell(tr, NULL), "code", NULL, report_jstr(c, "name"));
    report_cell(tr, report_jstr(c, "kind"));
    report_cell_num(tr, report_num(report_jnum(c, "max_error"), a, sizeof a));
    report_cell_num(tr, report_num(report_jnum(c, "limit"), a, sizeof a));
    report_cell_num(tr, kpi ? "" : report_num(report_jnum(c, "rms_error"), a, sizeof a));
    report_cell_num(tr, kpi ? "" : report_num(report_jnum(c, "x_at_max_error"), a, sizeof a));
    report_cell_num(tr, kpi ? "" : report_num(report_jnum(c, "points"), a, sizeof a));
    if (kpi) report_cell_num(tr, "");
    else report_cell_num(tr, report_textf_buf(a, sizeof a, "%.0f %%", 100 * report_jnum(c, "overlap")));
    report_cell(tr, report_jstr(c, "unit"));
    report_attr(report_cell(tr, pass ? "pass" : "FAIL"), "class", pass ? "pass" : "fail");
  }
  xmlNodePtr grid = report_el(sec, "div", "grid2");
  for (size_t i = 0; i < json_array_size(checks); i++) {
    json_t *c = json_array_get(checks, i);
    if (strcmp(report_jstr(c, "kind"), "channel")) continue;
    char *rel = g_strdup_printf("compare/overlay_%s.png", report_jstr(c, "name")), *path = g_build_filename(dir, rel, NULL);
    struct stat st;
    int rc = 0;
    if (stat(path, &st) == 0) {
      xmlNodePtr fig = report_figure(p, grid);
      char alt[200], a[40], b[40];
      snprintf(alt, sizeof alt, "overlay of %s on its reference", report_jstr(c, "name"));
      rc = report_png(fig, path, alt, err, errlen);
      char *cap = g_strdup_printf("%s against the reference over %s: max error %s %s (limit %s), %s (%s).", report_jstr(c, "name"),
                                  report_jstr(cmp, "x"), report_num(report_jnum(c, "max_error"), a, sizeof a),
                                  report_jstr(c, "unit"), report_num(report_jnum(c, "limit"), b, sizeof b),
                                  json_is_true(json_object_get(c, "pass")) ? "pass" : "FAIL", rel);
      report_figure_caption(p, fig, cap);
      g_free(cap);
    }
    g_free(rel), g_free(path);
    if (rc) return -1;
  }
  return 0;
}

static int plots_section(ReportPage *p, ReportNav *nav, const char *dir, char *err, size_t errlen) {
  char *plots = g_build_filename(dir, "plots", NULL);
  char **names = NULL;
  const int n = report_list(plots, NULL, ".svg", &names);
  int rc = 0;
  if (n > 0) {
    xmlNodePtr sec = report_nav_section(p, nav, "plots", "Plots");
    for (int i = 0; rc == 0 && i < n; i++) {
      char *path = g_build_filename(plots, names[i], NULL), *stem = g_strndup(names[i], strlen(names[i]) - 4);
      xmlNodePtr fig = report_figure(p, sec);
      rc = report_svg(p, fig, path, stem, err, errlen);
      char *cap = g_strdup_printf("%s (plots/%s; plots/%s.png beside it).", stem, names[i], stem);
      report_figure_caption(p, fig, cap);
      g_free(cap), g_free(stem), g_free(path);
    }
  }
  report_list_free(names, n);
  g_free(plots);
  return rc;
}

static int frames_section(ReportPage *p, ReportNav *nav, const char *dir, char *err, size_t errlen) {
  char *frames = g_build_filename(dir, "frames", NULL), *sheet = g_build_filename(frames, "contact_sheet.png", NULL);
  char **names = NULL;
  const int n = report_list(frames, "frame_", ".png", &names);
  report_list_free(names, n);
  struct stat st;
  int rc = 0;
  if (stat(sheet, &st) == 0) {
    xmlNodePtr sec = report_nav_section(p, nav, "frames", "Frames");
    xmlNodePtr fig = report_figure(p, sec);
    rc = report_png(fig, sheet, "contact sheet of the rendered frames", err, errlen);
    char *cap = g_strdup_printf("contact sheet: key frames of the %d rendered (frames/frame_*.png%s).", n > 0 ? n : 0,
                                report_exists(dir, "frames/video.mp4") ? ", frames/video.mp4" : "");
    report_figure_caption(p, fig, cap);
    g_free(cap);
  }
  g_free(frames), g_free(sheet);
  return rc;
}

static void model_section(ReportPage *p, ReportNav *nav, json_t *s) {
  json_t *m = json_object_get(s, "model");
  if (!m) return;
  xmlNodePtr sec = report_nav_section(p, nav, "model", "Model");
  char a[40];
  xmlNodePtr dl = report_pairs(sec);
  report_pair(dl, "bodies", report_num(report_jnum(m, "bodies"), a, sizeof a));
  report_pair(dl, "beam elements", report_num(report_jnum(m, "beam_elements"), a, sizeof a));
  report_pair(dl, "force elements", report_num(report_jnum(m, "force_elements"), a, sizeof a));
  report_pair(dl, "loads", report_num(report_jnum(m, "loads"), a, sizeof a));
  json_t *beams = json_object_get(m, "beams");
  for (size_t b = 0; b < json_array_size(beams); b++) {
    json_t *beam = json_array_get(beams, b), *el = json_object_get(beam, "elements");
    char c[40], d[40];
    xmlNodePtr h = report_el(sec, "h3", NULL);
    report_text(h, "beam ");
    report_el_text(h, "code", NULL, report_jstr(beam, "name"));
    xmlNodePtr para = report_el(sec, "p", NULL);
    report_textf(para, "L = %s mm, %zu elements, %s", report_num(report_jnum(beam, "length_mm"), a, sizeof a), json_array_size(el),
                 report_jstr(beam, "theory"));
    if (json_object_get(beam, "warping"))
      report_textf(para, "; thin-walled, warping %s; torsion stiffness of the whole beam %s N m/deg (St-Venant only %s N m/deg)",
                   report_jstr(beam, "warping"), report_num(report_jnum(beam, "torsion_stiffness_Nm_per_deg"), c, sizeof c),
                   report_num(report_jnum(beam, "torsion_stiffness_st_venant_Nm_per_deg"), d, sizeof d));
    report_text(para, ".");
    static const char *const head[] = {"element", "L [mm]", "EA [N]", "GJ [N m²]", "EIyy [N m²]", "EIzz [N m²]", "shear z [N/mm]"};
    char cap[200];
    snprintf(cap, sizeof cap, "section stiffnesses of %.100s, per element (GJ with warping as modelled)", report_jstr(beam, "name"));
    xmlNodePtr tb = report_table(p, sec, NULL, cap, 7, head);
    static const char *const keys[] = {"length_mm", "EA_N", "GJ_N_m2", "EIyy_N_m2", "EIzz_N_m2", "shear_z_N_per_mm"};
    for (size_t e = 0; e < json_array_size(el); e++) {
      xmlNodePtr tr = report_row(tb);
      report_cell_num(tr, report_textf_buf(a, sizeof a, "%zu", e));
      for (int k = 0; k < 6; k++) report_cell_num(tr, report_num(report_jnum(json_array_get(el, e), keys[k]), a, sizeof a));
    }
  }
  json_t *forces = json_object_get(m, "force_element_list");
  if (json_array_size(forces) > 0) {
    static const char *const head[] = {"force element", "type", "from", "to"};
    xmlNodePtr tb = report_table(p, sec, NULL, "force elements between bodies", 4, head);
    for (size_t i = 0; i < json_array_size(forces); i++) {
      json_t *f = json_array_get(forces, i);
      xmlNodePtr tr = report_row(tb);
      report_el_text(report_cell(tr, NULL), "code", NULL, report_jstr(f, "name"));
      report_cell(tr, report_jstr(f, "type"));
      report_cell(tr, report_jstr(f, "from"));
      report_cell(tr, report_jstr(f, "to"));
    }
  }
}

static void solver_section(ReportPage *p, ReportNav *nav, json_t *s) {
  json_t *sol = json_object_get(s, "solver"), *set = json_object_get(s, "settle");
  xmlNodePtr sec = report_nav_section(p, nav, "solver", "Solver");
  char a[40], b[40];
  xmlNodePtr dl = report_pairs(sec);
  report_pair(dl, "integration", report_jstr(sol, "method"));
  if (json_object_get(sol, "equilibria")) report_pair(dl, "equilibria", report_jstr(sol, "equilibria"));
  report_pair(dl, "step", report_textf_buf(a, sizeof a, "%s s", report_num(report_jnum(sol, "step_s"), b, sizeof b)));
  report_pair(dl, "steps", report_num(report_jnum(s, "steps"), a, sizeof a));
  report_pair(dl, "simulated time", report_textf_buf(a, sizeof a, "%s s", report_num(report_jnum(s, "simulated_time_s"), b, sizeof b)));
  if (json_object_get(s, "quasi_static_points"))
    report_pair(dl, "quasi-static points", report_num(report_jnum(s, "quasi_static_points"), a, sizeof a));
  report_pair(dl, "rows per step", report_num(report_jnum(sol, "rows_per_step"), a, sizeof a));
  report_pair(dl, "coordinates (half bandwidth)",
              report_textf_buf(a, sizeof a, "%.0f (%.0f)", report_jnum(sol, "coordinates"), report_jnum(sol, "half_bandwidth")));
  report_pair(dl, "linear solver", report_jstr(sol, "linear_solver"));
  report_pair(dl, "engine", report_jstr(sol, "engine"));
  if (!json_is_object(set)) return;
  char c[40], d[40];
  report_pair(dl, "settled", json_is_true(json_object_get(set, "settled")) ? "yes" : "no");
  report_pair(dl, "velocity residual (tolerance)",
              report_textf_buf(c, sizeof c, "%s (%s) mm/s", report_num(report_jnum(set, "velocity_residual_mm_s"), a, sizeof a),
                               report_num(report_jnum(set, "velocity_tolerance_mm_s"), b, sizeof b)));
  report_pair(dl, "angular velocity residual (tolerance)",
              report_textf_buf(d, sizeof d, "%s (%s) deg/s", report_num(report_jnum(set, "angular_velocity_residual_deg_s"), a, sizeof a),
                               report_num(report_jnum(set, "angular_velocity_tolerance_deg_s"), b, sizeof b)));
  report_pair(dl, "force residual (tolerance)",
              report_textf_buf(c, sizeof c, "%s (%s)", report_num(report_jnum(set, "force_residual"), a, sizeof a),
                               report_num(report_jnum(set, "force_tolerance"), b, sizeof b)));
  json_t *pts = json_object_get(set, "points");
  if (json_array_size(pts) == 0) return;
  const int travel = json_object_get(json_array_get(pts, 0), "travel_input") != NULL ||
                     json_object_get(json_array_get(pts, 0), "travel_input_mm") != NULL;
  static const char *const head_t[] = {"point", "travel [mm]", "method", "settled", "steps", "Newton iterations", "correction",
                                       "force residual"};
  static const char *const head_l[] = {"point", "load factor", "method", "settled", "steps", "Newton iterations", "correction",
                                       "force residual"};
  xmlNodePtr tb = report_table(p, sec, NULL, "every equilibrium point: how it was found and its residual (summary.json settle.points)", 8,
                               travel ? head_t : head_l);
  for (size_t i = 0; i < json_array_size(pts); i++) {
    json_t *pt = json_array_get(pts, i);
    xmlNodePtr tr = report_row(tb);
    report_cell_num(tr, report_textf_buf(a, sizeof a, "%zu", i + 1));
    report_cell_num(tr, report_num(report_jnum(pt, travel ? "travel_input_mm" : "load_factor"), a, sizeof a));
    report_cell(tr, report_jstr(pt, "method"));
    const int ok = json_is_true(json_object_get(pt, "settled"));
    report_attr(report_cell(tr, ok ? "yes" : "NO"), "class", ok ? "pass" : "fail");
    report_cell_num(tr, report_num(report_jnum(pt, "steps"), a, sizeof a));
    report_cell_num(tr, json_object_get(pt, "iterations") ? report_num(report_jnum(pt, "iterations"), a, sizeof a) : "");
    report_cell_num(tr, json_object_get(pt, "correction") ? report_num(report_jnum(pt, "correction"), a, sizeof a) : "");
    report_cell_num(tr, report_num(report_jnum(pt, "force_residual"), a, sizeof a));
  }
}

/* Warnings: the compiler's (summary.json) and the run's (run.log lines "warning: ..."). */
static void warnings_section(ReportPage *p, ReportNav *nav, const char *dir, json_t *s) {
  xmlNodePtr sec = report_nav_section(p, nav, "warnings", "Warnings");
  xmlNodePtr ul = report_el(sec, "ul", "warnings");
  int n = 0;
  json_t *w = json_object_get(s, "warnings");
  for (size_t i = 0; i < json_array_size(w); i++, n++) report_el_text(ul, "li", NULL, json_string_value(json_array_get(w, i)));
  char *log = NULL;
  char *path = g_build_filename(dir, "run.log", NULL);
  if (g_file_get_contents(path, &log, NULL, NULL)) {
    char **lines = g_strsplit(log, "\n", -1);
    for (int i = 0; lines[i]; i++)
      if (!strncmp(lines[i], "warning: ", 9)) report_el_text(ul, "li", NULL, lines[i] + 9), n++;
    g_strfreev(lines);
    g_free(log);
  }
  g_free(path);
  if (n == 0) {
    xmlUnlinkNode(ul);
    xmlFreeNode(ul);
    report_el_text(sec, "p", "muted", "None: the compiler accepted the rig without a warning and the run logged none.");
  }
}

int report_run(const char *dir, const char *const *sets, int nset, char *err, size_t errlen) {
  json_t *s = report_read_json(dir, "summary.json", err, errlen);
  if (!s) return -1;
  json_t *cmp = NULL;
  if (json_object_get(s, "compare") && report_exists(dir, "compare/compare.json") &&
      !(cmp = report_read_json(dir, "compare/compare.json", err, errlen))) {
    json_decref(s);
    return -1;
  }
  char line[1400];
  verdict(s, cmp, line, sizeof line);
  ReportPage p;
  ReportNav nav;
  int rc = report_page_new(&p, report_jstr(s, "rig"), "ctbarig run report", report_jstr(s, "status"), line);
  if (rc) snprintf(err, errlen, "report.html: out of memory");
  if (rc == 0) {
    report_nav_init(&p, &nav);
    rig_section(&p, &nav, s, sets, nset);
    kpi_section(&p, &nav, s, cmp);
    if (cmp) rc = compare_section(&p, &nav, dir, cmp, err, errlen);
  }
  if (rc == 0) rc = plots_section(&p, &nav, dir, err, errlen);
  if (rc == 0) rc = frames_section(&p, &nav, dir, err, errlen);
  if (rc == 0) {
    model_section(&p, &nav, s);
    solver_section(&p, &nav, s);
    warnings_section(&p, &nav, dir, s);
    report_footer(&p, "the files of this run directory: summary.json, run.log, plots/, compare/ and frames/ (wall time "
                      "left out, so the same rig gives the same page)");
    char *out = g_build_filename(dir, "report.html", NULL);
    rc = report_page_write(&p, out, err, errlen);
    g_free(out);
  }
  if (rc && !strcmp(report_jstr(s, "status"), "failed") && report_jstr(s, "message")[0]) {
    char *why = g_strdup_printf("%s; then %s", report_jstr(s, "message"), err); /* what failed first comes first */
    snprintf(err, errlen, "%s", why);
    g_free(why);
  }
  report_page_free(&p);
  json_decref(cmp);
  json_decref(s);
  return rc;
}
