/* test_report.c: DIR/report.html of runs and studies (src/report/).
 *  - the parts: base64 against RFC 4648's test vectors; every string from a rig or a user is
 *    escaped (markup, quotes, ampersands) and invalid UTF-8 is repaired; two inline SVGs with the
 *    same ids get page-unique ids with their references rewritten, their scripts and event
 *    attributes dropped; numbers with a real minus sign and "-" for NaN;
 *  - a real run of the reference rig with --frames and a --set: the page holds every KPI of
 *    summary.json (name, value as %.6g, unit), the comparison's check count and verdict, the
 *    contact sheet as an embedded PNG, every plot as inline SVG, the override; it loads nothing
 *    (no http:, no src= but data: URIs); the same rig gives the same bytes;
 *  - a run that does not settle: the badge says not_settled with the point's residual, never ok;
 *    one that diverges: failed, with summary.json's message;
 *  - a study: DIR/report.html with the counts, the found design and the tornado charts; a
 *    study with a design that did not settle is complete_with_failures, its quoted CSV message
 *    one escaped cell, a KPI's range over the designs that have it;
 *  - in a real headless browser (Debian chromium), one invocation: the page loads without a
 *    console message (checked against a probe page whose console.error must be seen), the DOM
 *    (--dump-dom) has the KPI table with every KPI, a screenshot 1280 px wide (read with libpng)
 *    is not blank and shows the header band and a table header row where the KPI table is, and
 *    --print-to-pdf gives a valid PDF (%PDF- header, startxref pointing at its xref table,
 *    %%EOF, a page count of at least one that matches its page objects). Without chromium the
 *    test says so loudly and is skipped (exit 77). */
#define _GNU_SOURCE /* memmem */
#include <errno.h>
#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <glib.h>
#include <jansson.h>

#include "check.h"
#include "files.h"
#include "report/embed.h"
#include "report/html.h"
#include "report/report.h"

#define RIG CTBARIG_SOURCE_DIR "/rigs/ctba_opposite_wheel_travel.yaml"
#define STUDY CTBARIG_SOURCE_DIR "/rigs/studies/ctba_target.yaml"
#define SKIP 77

static char tmp[] = "/tmp/ctbarig_report_XXXXXX";

static int sh(const char *cmd) {
  const int status = system(cmd);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

static char *path_in(const char *a, const char *b) { return g_build_filename(tmp, a, b, NULL); }

/* ---- the parts ---- */

static void test_base64(void) {
  static const char *const in[] = {"", "f", "fo", "foo", "foob", "fooba", "foobar"};
  static const char *const out[] = {"", "Zg==", "Zm8=", "Zm9v", "Zm9vYg==", "Zm9vYmE=", "Zm9vYmFy"}; /* RFC 4648 s. 10 */
  for (int i = 0; i < 7; i++) {
    char *b = report_base64((const unsigned char *)in[i], strlen(in[i]));
    CHECK(b && strcmp(b, out[i]) == 0);
    g_free(b);
  }
}

static void test_numbers(void) {
  char b[40];
  CHECK(strcmp(report_num(-0.5, b, sizeof b), "\xe2\x88\x92" "0.5") == 0);
  CHECK(strcmp(report_num(981.8662256, b, sizeof b), "981.866") == 0);
  CHECK(strcmp(report_num(NAN, b, sizeof b), "-") == 0);
  CHECK(strcmp(report_num(-0.0, b, sizeof b), "0") == 0);
  CHECK(strcmp(report_num(1.5e-7, b, sizeof b), "1.5e-07") == 0);
}

/* A page with hostile strings: nothing of them may survive as markup. */
static void test_escaping(void) {
  ReportPage p;
  const char *evil = "<script>alert(\"x\")</script> & 'q' \xff end";
  CHECK(report_page_new(&p, evil, "test report", "ok\" onclick=\"x", evil) == 0);
  xmlNodePtr s = report_section(&p, "s", evil);
  xmlNodePtr a = report_el_text(s, "a", NULL, "link");
  report_attr(a, "title", "\"><img src=x onerror=alert(1)>");
  report_attr(report_el_text(s, "b", NULL, "both"), "title", "x' onclick='y\" onmouseover=\"z");
  char *file = path_in("escape.html", NULL), err[512] = "";
  CHECK(report_page_write(&p, file, err, sizeof err) == 0);
  report_page_free(&p);
  char *html = read_file(file);
  CHECK(html && !strstr(html, "<script>"));
  CHECK(html && !strstr(html, "<img"));
  CHECK_STR_CONTAINS(html, "&lt;script&gt;alert(");
  CHECK_STR_CONTAINS(html, " &amp; ");
  /* An attribute value is quoted with the quote it does not hold, or with " and &quot;. */
  CHECK_STR_CONTAINS(html, "<span class='badge ok\" onclick=\"x'>");
  CHECK_STR_CONTAINS(html, "title='\"&gt;&lt;img src=x onerror=alert(1)&gt;'");
  CHECK_STR_CONTAINS(html, "title=\"x' onclick='y&quot; onmouseover=&quot;z\"");
  CHECK(html && g_utf8_validate(html, -1, NULL)); /* the 0xff byte repaired, not passed on */
  CHECK_STR_CONTAINS(html, "<!DOCTYPE html>");
  free(html);
  g_free(file);
}

static void test_svg_ids(void) {
  const char *svg = "<?xml version=\"1.0\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" "
                    "xmlns:xlink=\"http://www.w3.org/1999/xlink\" width=\"1280pt\" height=\"720pt\" viewBox=\"0 0 1280 720\" "
                    "onload=\"alert(1)\"><clipPath id=\"c0\"><rect width=\"5\" height=\"5\"/></clipPath>"
                    "<script>alert(2)</script><style>@import url(http://example.org/x.css);</style>"
                    "<a xlink:href=\"javascript:alert(3)\"><rect fill=\"url(http://example.org/p)\" width=\"1\" height=\"1\"/></a>"
                    "<g clip-path=\"url(#c0)\"><use xlink:href=\"#c0\"/></g></svg>\n";
  char *a = path_in("a.svg", NULL), *b = path_in("b.svg", NULL), *out = path_in("svg.html", NULL), err[512] = "";
  write_file(a, svg);
  write_file(b, svg);
  ReportPage p;
  CHECK(report_page_new(&p, "svg", "test report", "ok", "two plots") == 0);
  CHECK(report_svg(&p, p.main, a, "first", err, sizeof err) == 0);
  CHECK(report_svg(&p, p.main, b, "second", err, sizeof err) == 0);
  write_file(a, "<html>not an svg</html>");
  CHECK(report_svg(&p, p.main, a, "bad", err, sizeof err) == -1);
  CHECK_STR_CONTAINS(err, "not an SVG file");
  CHECK(report_page_write(&p, out, err, sizeof err) == 0);
  report_page_free(&p);
  char *html = read_file(out);
  CHECK_STR_CONTAINS(html, "id=\"s1-c0\"");
  CHECK_STR_CONTAINS(html, "id=\"s2-c0\"");
  CHECK_STR_CONTAINS(html, "clip-path=\"url(#s1-c0)\"");
  CHECK_STR_CONTAINS(html, "clip-path=\"url(#s2-c0)\"");
  CHECK_STR_CONTAINS(html, "href=\"#s2-c0\"");
  CHECK(html && !strstr(html, "id=\"c0\"") && !strstr(html, "alert") && !strstr(html, "1280pt"));
  CHECK(html && !strstr(html, "example.org") && !strstr(html, "javascript")); /* nothing out of the page */
  free(html);
  g_free(a), g_free(b), g_free(out);
}

/* ---- real runs ---- */

/* Every KPI of summary.json is on the page: its name, its value as %.6g (U+2212 minus), its unit. */
static int kpis_on_page(const char *html, json_t *summary) {
  json_t *kpi = json_object_get(summary, "kpi"), *units = json_object_get(json_object_get(summary, "units"), "kpi"), *v;
  const char *name;
  int n = 0;
  json_object_foreach(kpi, name, v) {
    char want[200], num[40];
    snprintf(num, sizeof num, "%.6g", json_real_value(v));
    snprintf(want, sizeof want, "<code>%s</code></td>\n<td class=\"num\">%s%s</td>\n<td>%s</td>", name,
             num[0] == '-' ? "&minus;" : "", num[0] == '-' ? num + 1 : num, json_string_value(json_object_get(units, name)));
    CHECK_STR_CONTAINS(html, want);
    n++;
  }
  return n;
}

static char *run_dir;

static void test_run_report(void) {
  char cmd[2048];
  run_dir = path_in("run", NULL);
  snprintf(cmd, sizeof cmd,
           "%s run %s --out %s --quiet --frames --set 'render={width: 640, height: 360}' >%s/run.out 2>&1",
           CTBARIG_BINARY, RIG, run_dir, tmp);
  CHECK(sh(cmd) == 0);
  char *file = path_in("run", "report.html"), *sum = path_in("run", "summary.json"), *cmpf = path_in("run", "compare/compare.json");
  char *html = read_file(file);
  json_t *summary = json_load_file(sum, 0, NULL), *cmp = json_load_file(cmpf, 0, NULL);
  CHECK(html && summary && cmp);
  if (!html || !summary || !cmp) return;
  CHECK(kpis_on_page(html, summary) >= 7);
  const size_t nchecks = json_array_size(json_object_get(cmp, "checks"));
  char want[200];
  CHECK(nchecks >= 10 && json_integer_value(json_object_get(cmp, "failed")) == 0);
  snprintf(want, sizeof want, "<span class=\"badge pass\">pass</span>The run settled and all %zu checks against its reference", nchecks);
  CHECK_STR_CONTAINS(html, want);
  CHECK_STR_CONTAINS(html, "<code>render={width: 640, height: 360}</code>"); /* the overrides */
  CHECK_STR_CONTAINS(html, "<img src=\"data:image/png;base64,iVBORw0KGgo"); /* the PNG signature, base64 */
  CHECK_STR_CONTAINS(html, "alt=\"contact sheet of the rendered frames\"");
  CHECK_STR_CONTAINS(html, "alt=\"overlay of roll_torque on its reference\"");
  int svgs = 0, nplot = 0, foreign = 0;
  for (const char *p = html; (p = strstr(p, "<svg ")); p++) svgs++;
  char *plots = g_build_filename(run_dir, "plots", NULL);
  GDir *d = g_dir_open(plots, 0, NULL); /* the plots the run wrote */
  for (const char *n; d && (n = g_dir_read_name(d));) nplot += g_str_has_suffix(n, ".svg");
  if (d) g_dir_close(d);
  g_free(plots);
  CHECK(nplot >= 4 && svgs == nplot);
  for (const char *p = html; (p = strstr(p, "http")); p++) foreign += strncmp(p, "http://www.w3.org/", 18) != 0;
  CHECK(foreign == 0); /* nothing to fetch: the only URLs are the SVG namespaces */
  int srcs = 0, data = 0;
  for (const char *p = html; (p = strstr(p, " src=\"")); p++) srcs++, data += strncmp(p + 6, "data:", 5) == 0;
  CHECK(srcs >= 9 && srcs == data);
  /* The section stiffnesses from summary.json's model block: the torsion beam's elements. */
  CHECK_STR_CONTAINS(html, "section stiffnesses of axle.beam, per element");
  json_t *beam0 = json_array_get(json_object_get(json_object_get(summary, "model"), "beams"), 0);
  const double kt = json_real_value(json_object_get(beam0, "torsion_stiffness_Nm_per_deg"));
  CHECK(kt > 10.0 && kt < 50.0); /* the reference beam: about 26 N m/deg */
  snprintf(want, sizeof want, "torsion stiffness of the whole beam %g N m/deg", kt);
  CHECK_STR_CONTAINS(html, want);
  /* The same rig again: the same bytes (the wall time is not on the page). */
  char *again = path_in("again", NULL);
  snprintf(cmd, sizeof cmd, "%s run %s --out %s --quiet --frames --set 'render={width: 640, height: 360}' >/dev/null 2>&1",
           CTBARIG_BINARY, RIG, again);
  CHECK(sh(cmd) == 0);
  char *file2 = path_in("again", "report.html"), *html2 = read_file(file2);
  CHECK(html2 && strlen(html) == strlen(html2) && strcmp(html, html2) == 0);
  free(html), free(html2);
  json_decref(summary), json_decref(cmp);
  g_free(file), g_free(file2), g_free(sum), g_free(cmpf), g_free(again);
}

static void test_not_settled(void) {
  char cmd[2048];
  char *dir = path_in("unsettled", NULL);
  snprintf(cmd, sizeof cmd, "%s run %s/rigs/cantilever_table1.yaml --out %s --quiet --set test.solver=dynamic --set test.max_time=0.06 "
           ">/dev/null 2>&1", CTBARIG_BINARY, CTBARIG_SOURCE_DIR, dir);
  CHECK(sh(cmd) == 3);
  char *file = path_in("unsettled", "report.html"), *html = read_file(file);
  CHECK_STR_CONTAINS(html, "<span class=\"badge not_settled\">not_settled</span>Not settled: ");
  CHECK_STR_CONTAINS(html, "(load factor 1) did not settle within test.max_time: equilibrium residual ");
  CHECK_STR_CONTAINS(html, "these numbers are what it had, not results");
  CHECK(html && !strstr(html, "badge ok") && !strstr(html, "badge pass"));
  free(html);
  g_free(file), g_free(dir);
}

/* A run that fails: the badge says failed, the header says why, and the page still has the rig. */
static void test_failed(void) {
  char cmd[2048];
  char *dir = path_in("diverged", NULL);
  snprintf(cmd, sizeof cmd, "%s run %s/rigs/cantilever_table1.yaml --out %s --quiet --set test.solver=dynamic "
           "--set test.integrator=explicit --set test.step=1e-4 --set model.beams.beam.elements=4 >/dev/null 2>&1",
           CTBARIG_BINARY, CTBARIG_SOURCE_DIR, dir);
  CHECK(sh(cmd) == 3);
  char *file = path_in("diverged", "report.html"), *sum = path_in("diverged", "summary.json"), *html = read_file(file);
  json_t *s = json_load_file(sum, 0, NULL);
  const char *msg = json_string_value(json_object_get(s, "message"));
  CHECK(msg && strstr(msg, "diverged"));
  char want[1200];
  snprintf(want, sizeof want, "<span class=\"badge failed\">failed</span>Failed: %s. Its numbers are not results.", msg ? msg : "?");
  CHECK_STR_CONTAINS(html, want);
  CHECK_STR_CONTAINS(html, "<code>model.beams.beam.elements=4</code>");
  CHECK(html && !strstr(html, "badge ok") && !strstr(html, "badge pass"));
  json_decref(s);
  free(html);
  g_free(file), g_free(sum), g_free(dir);
}

static void test_study_report(void) {
  char cmd[2048];
  char *dir = path_in("study", NULL);
  snprintf(cmd, sizeof cmd, "cd %s && %s study %s --out %s --jobs 2 --set opposite:test.points=9 >%s/study.out 2>&1", tmp,
           CTBARIG_BINARY, STUDY, dir, tmp);
  CHECK(sh(cmd) == 0);
  char *file = path_in("study", "report.html"), *sj = path_in("study", "study.json"), *html = read_file(file);
  json_t *s = json_load_file(sj, 0, NULL);
  json_t *c = json_object_get(s, "counts"), *opt = json_object_get(s, "optimise");
  char want[300];
  snprintf(want, sizeof want, "%lld of %lld designs complete, %lld with every test ok",
           json_integer_value(json_object_get(c, "complete")), json_integer_value(json_object_get(c, "designs")),
           json_integer_value(json_object_get(c, "all_tests_ok")));
  CHECK_STR_CONTAINS(html, want);
  CHECK(json_integer_value(json_object_get(c, "designs")) == 9);
  snprintf(want, sizeof want, "the optimiser (bobyqa, %lld evaluations, %s) found a design that %s the targets",
           json_integer_value(json_object_get(opt, "evaluations")), json_string_value(json_object_get(opt, "result")),
           json_is_true(json_object_get(opt, "targets_met")) ? "meets" : "does not meet");
  CHECK_STR_CONTAINS(html, want);
  char num[40];
  snprintf(num, sizeof num, "%.6g", json_real_value(json_object_get(json_object_get(opt, "best"), "wall")));
  snprintf(want, sizeof want, "<td class=\"num\">%s</td>", num); /* the found wall thickness */
  CHECK_STR_CONTAINS(html, want);
  CHECK_STR_CONTAINS(html, "alt=\"tornado chart opposite.roll_stiffness_Nm_per_deg\"");
  CHECK_STR_CONTAINS(html, "alt=\"scatter plot opposite.roll_stiffness_Nm_per_deg\"");
  CHECK(html && !strstr(html, "wall_time"));
  json_decref(s);
  free(html);
  g_free(file), g_free(sj), g_free(dir);
}

/* A study directory written by hand: a design whose test did not settle makes the study
 * complete_with_failures, never complete; a quoted message with a comma and markup is one cell,
 * escaped. */
static void test_study_status(void) {
  char *dir = path_in("handmade", NULL), err[512] = "";
  g_mkdir_with_parents(dir, 0777);
  char *json = path_in("handmade", "study.json"), *csv = path_in("handmade", "results.csv");
  write_file(json, "{\"study\": \"hand<made>\", \"file\": \"s.yaml\", \"tests\": [{\"name\": \"t\", \"rig\": \"r.yaml\"}],"
                   " \"parameters\": [{\"name\": \"wall\", \"unit\": \"mm\", \"base\": 6, \"low\": 5, \"high\": 7}],"
                   " \"design\": {\"type\": \"full_factorial\", \"levels\": 3}, \"targets\": [],"
                   " \"counts\": {\"designs\": 3, \"complete\": 3, \"all_tests_ok\": 2, \"met_targets\": 0,"
                   " \"tests\": {\"ok\": 2, \"not_settled\": 1, \"failed\": 0, \"invalid\": 0}}, \"evaluated_now\": 3,"
                   " \"resumed\": 0, \"wall_time_s\": 1.5, \"engine\": {\"type\": \"local\"}}\n");
  write_file(csv, "id,wall [mm],t.status,t.k [N/mm],t.message\n1,5,ok,10.5,\n2,6,not_settled,,\"did not settle, <b>at all</b>\"\n"
                  "3,7,ok,-12.25,\n");
  CHECK(report_study(dir, err, sizeof err) == 0);
  char *file = path_in("handmade", "report.html"), *html = read_file(file);
  CHECK_STR_CONTAINS(html, "<span class=\"badge complete_with_failures\">complete_with_failures</span>"
                           "3 of 3 designs complete, 2 with every test ok.");
  CHECK_STR_CONTAINS(html, "<h1>hand&lt;made&gt;</h1>");
  CHECK_STR_CONTAINS(html, "<td class=\"fail\">not_settled</td>");
  /* t.k over the designs that have it: 10.5 and -12.25 (min, max), 2 of 3. */
  CHECK_STR_CONTAINS(html, "<td><code>t.k</code></td>\n<td>N/mm</td>\n<td class=\"num\">&minus;12.25</td>\n"
                           "<td class=\"num\">10.5</td>\n<td class=\"num\">2 of 3</td>");
  CHECK(html && !strstr(html, "wall_time") && !strstr(html, "<b>"));
  write_file(csv, "id,\"unterminated\n");
  CHECK(report_study(dir, err, sizeof err) == -1); /* a results.csv libcsv cannot read: named */
  CHECK_STR_CONTAINS(err, "results.csv: ");
  free(html);
  g_free(file), g_free(json), g_free(csv), g_free(dir);
}

/* ---- in a real browser ---- */

static char *chromium(void) {
  static const char *const names[] = {"chromium", "chromium-browser", "google-chrome"};
  const char *path = getenv("PATH");
  for (int i = 0; i < 3; i++) {
    char **dirs = g_strsplit(path ? path : "/usr/bin", ":", -1);
    for (int k = 0; dirs[k]; k++) {
      char *p = g_build_filename(dirs[k], names[i], NULL);
      if (access(p, X_OK) == 0) {
        g_strfreev(dirs);
        return p;
      }
      g_free(p);
    }
    g_strfreev(dirs);
  }
  return NULL;
}

/* Headless chromium on each of the n urls at once: the DOM to OUT.dom, its log to OUT.log, a
 * 1280 px screenshot to OUT.png, the printed page to OUT.pdf. 0 if every one exited 0. */
static int browse(const char *exe, int n, const char *const *url, const char *const *out) {
  GString *cmd = g_string_new("fail=0; ");
  for (int i = 0; i < n; i++)
    g_string_append_printf(cmd,
                           "timeout 180 %s --headless --no-sandbox --disable-gpu --hide-scrollbars --no-first-run "
                           "--user-data-dir=%s.profile --enable-logging=stderr --v=0 --window-size=1280,1400 "
                           "--screenshot=%s.png --print-to-pdf=%s.pdf --no-pdf-header-footer --dump-dom '%s' >%s.dom 2>%s.log & ",
                           exe, out[i], out[i], out[i], url[i], out[i], out[i]);
  for (int i = 0; i < n; i++) g_string_append(cmd, "wait -n || fail=1; ");
  g_string_append(cmd, "exit $fail");
  char *bash = g_strdup_printf("bash -c \"%s\"", cmd->str);
  const int rc = sh(bash);
  g_free(bash);
  g_string_free(cmd, TRUE);
  return rc;
}

/* Console messages chromium logged ("INFO:CONSOLE..."): their number. */
static int console_messages(const char *log) {
  int n = 0;
  for (const char *p = log; p && (p = strstr(p, ":CONSOLE")); p++) n++;
  return n;
}

typedef struct {
  unsigned w, h;
  unsigned char *rgb;
} Shot;

static int read_shot(const char *path, Shot *s) {
  png_image im;
  memset(&im, 0, sizeof im);
  im.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&im, path)) return -1;
  im.format = PNG_FORMAT_RGB;
  s->w = im.width, s->h = im.height;
  s->rgb = malloc(PNG_IMAGE_SIZE(im));
  if (!s->rgb || !png_image_finish_read(&im, NULL, s->rgb, 0, NULL)) {
    png_image_free(&im);
    return -1;
  }
  return 0;
}

static int is(const unsigned char *px, int r, int g, int b) { return abs(px[0] - r) <= 2 && abs(px[1] - g) <= 2 && abs(px[2] - b) <= 2; }

/* The longest run of pixels of colour (r, g, b) in row y. */
static unsigned run_in_row(const Shot *s, unsigned y, int r, int g, int b) {
  unsigned best = 0, cur = 0;
  for (unsigned x = 0; x < s->w; x++) {
    cur = is(s->rgb + 3 * ((size_t)y * s->w + x), r, g, b) ? cur + 1 : 0;
    if (cur > best) best = cur;
  }
  return best;
}

static void check_screenshot(const char *path) {
  Shot s = {0, 0, NULL};
  CHECK(read_shot(path, &s) == 0);
  if (!s.rgb) return;
  CHECK(s.w == 1280 && s.h == 1400);
  size_t ink = 0;
  GHashTable *colours = g_hash_table_new(g_direct_hash, g_direct_equal);
  for (size_t i = 0; i < (size_t)s.w * s.h; i++) {
    const unsigned char *px = s.rgb + 3 * i;
    ink += px[0] < 200 || px[1] < 200 || px[2] < 200;
    g_hash_table_add(colours, GUINT_TO_POINTER((unsigned)px[0] << 16 | (unsigned)px[1] << 8 | px[2]));
  }
  const double inked = (double)ink / ((double)s.w * s.h);
  const unsigned ncolour = g_hash_table_size(colours);
  printf("screenshot: %u x %u px, %.1f %% inked, %u colours\n", s.w, s.h, 100 * inked, ncolour);
  CHECK(inked > 0.05 && inked < 0.8); /* not blank, not a solid fill */
  CHECK(ncolour > 100);               /* text (anti-aliased), badges, tables */
  CHECK(run_in_row(&s, 10, 0x16, 0x32, 0x4f) == s.w); /* the header band across the page */
  /* The KPI table's header row (the page's first table, in the first screen): a band of the
   * table-head colour at least 500 px wide, with dark text inside it. */
  unsigned first = 0;
  for (unsigned y = 150; y < s.h && !first; y++)
    if (run_in_row(&s, y, 0xdf, 0xe7, 0xf0) >= 500) first = y;
  printf("screenshot: the KPI table's header row at y = %u px\n", first);
  CHECK(first > 150 && first < 1000);
  int text = 0;
  for (unsigned y = first; first && y < first + 24 && y < s.h; y++)
    for (unsigned x = 0; x < s.w; x++) text += s.rgb[3 * ((size_t)y * s.w + x)] < 90;
  CHECK(text > 40);
  g_hash_table_destroy(colours);
  free(s.rgb);
}

/* The last occurrence of needle in the len bytes at hay (a PDF has NUL bytes: no str*). */
static const char *last(const char *hay, size_t len, const char *needle) {
  const size_t n = strlen(needle);
  for (size_t i = len >= n ? len - n + 1 : 0; i-- > 0;)
    if (memcmp(hay + i, needle, n) == 0) return hay + i;
  return NULL;
}

/* A PDF: header, trailer, startxref pointing at the xref table, pages. Its page count. */
static int check_pdf(const char *path) {
  gchar *pdf = NULL;
  gsize len = 0;
  CHECK(g_file_get_contents(path, &pdf, &len, NULL));
  if (!pdf || len < 64) return 0;
  CHECK(memcmp(pdf, "%PDF-", 5) == 0);
  CHECK(last(pdf + len - 32, 32, "%%EOF") != NULL);
  const char *sx = last(pdf, len, "startxref");
  const long off = sx ? strtol(sx + 9, NULL, 10) : -1;
  CHECK(off > 0 && (gsize)off < len && strncmp(pdf + off, "xref", 4) == 0);
  CHECK(last(pdf, len, "trailer") != NULL);
  int leaves = 0, count = 0;
  for (const char *p = pdf, *end = pdf + len; (p = memmem(p, (size_t)(end - p), "/Type /Page", 11)); p += 11) {
    if (p + 11 < end && p[11] == 's') {
      const char *c = memmem(p, (size_t)(end - p) < 200 ? (size_t)(end - p) : 200, "/Count ", 7);
      if (c && atoi(c + 7) > count) count = atoi(c + 7); /* the root's count is the largest */
    } else {
      leaves++;
    }
  }
  printf("pdf: %zu bytes, %d pages (%d page objects)\n", (size_t)len, count, leaves);
  CHECK(count >= 1 && count == leaves);
  g_free(pdf);
  return count;
}

static int test_browser(void) {
  char *exe = chromium();
  if (!exe) {
    fprintf(stderr, "\n*** test_report: SKIPPED the browser checks: chromium is not installed (Debian package chromium, "
                    "in tools/lib.sh's package list; tools/test installs it) ***\n\n");
    return SKIP;
  }
  /* The probe: a page that writes to the console must be seen to do so, or the check below
   * proves nothing. */
  char *probe = path_in("probe.html", NULL), *probe_out = path_in("probe", NULL);
  write_file(probe, "<!DOCTYPE html><html><body><p>probe</p><script>console.error('ctbarig-probe')</script></body></html>\n");
  char *page = path_in("run", "report.html"), *out = path_in("browser", NULL);
  char *probe_url = g_strconcat("file://", probe, NULL), *url = g_strconcat("file://", page, NULL);
  const char *urls[2] = {probe_url, url}, *outs[2] = {probe_out, out};
  CHECK(browse(exe, 2, urls, outs) == 0);
  char *logf = g_strconcat(probe_out, ".log", NULL), *log = read_file(logf);
  CHECK(console_messages(log) == 1);
  CHECK_STR_CONTAINS(log, "ctbarig-probe");
  free(log), g_free(logf), g_free(probe_url);
  logf = g_strconcat(out, ".log", NULL);
  log = read_file(logf);
  CHECK(log != NULL);
  CHECK(console_messages(log) == 0);
  if (console_messages(log)) fprintf(stderr, "chromium's log:\n%s\n", log);
  /* The DOM as the browser built it: the KPI table and every KPI of summary.json in it. */
  char *domf = g_strconcat(out, ".dom", NULL), *dom = read_file(domf), *sum = path_in("run", "summary.json");
  json_t *summary = json_load_file(sum, 0, NULL);
  const char *table = dom ? strstr(dom, "<table class=\"kpi\">") : NULL;
  CHECK(table != NULL);
  const char *end = table ? strstr(table, "</table>") : NULL;
  CHECK_STR_CONTAINS(table, "Table 1: the run's KPIs");
  const char *name;
  json_t *v;
  json_object_foreach(json_object_get(summary, "kpi"), name, v) {
    char cell[120];
    snprintf(cell, sizeof cell, "<td><code>%s</code></td>", name);
    const char *at = table ? strstr(table, cell) : NULL;
    CHECK(at && at < end);
  }
  char *shot = g_strconcat(out, ".png", NULL), *pdf = g_strconcat(out, ".pdf", NULL);
  check_screenshot(shot);
  check_pdf(pdf);
  json_decref(summary);
  free(log), free(dom);
  g_free(logf), g_free(domf), g_free(sum), g_free(shot), g_free(pdf), g_free(url), g_free(page), g_free(out);
  g_free(probe), g_free(probe_out), g_free(exe);
  return 0;
}

int main(void) {
  if (!mkdtemp(tmp)) {
    perror("mkdtemp");
    return 1;
  }
  test_base64();
  test_numbers();
  test_escaping();
  test_svg_ids();
  test_run_report();
  test_not_settled();
  test_failed();
  test_study_report();
  test_study_status();
  const int browser = test_browser();
  char cmd[256];
  snprintf(cmd, sizeof cmd, "rm -rf %s", tmp);
  if (!check_failures && sh(cmd) != 0) fprintf(stderr, "could not remove %s\n", tmp);
  if (check_failures) fprintf(stderr, "test_report: the files are in %s\n", tmp);
  const int rc = check_report("test_report");
  return rc ? rc : browser;
}
