/* command.c (compare): `ctbarig compare RESULT REFERENCE.csv [options]` and the comparison a
 * rig's `compare:` block asks for after a run: both end here, in cmp_check(). */
#include "compare/command.h"

#include "cli/cli.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static const char *const USAGE =
    "usage: ctbarig compare RESULT REFERENCE.csv --x NAME --tol NAME=TOL [...] [options]\n"
    "\n"
    "RESULT is a run directory (its channels.csv and summary.json) or a CSV file. REFERENCE is a\n"
    "CSV with a header of names, optionally with units ('name [unit]'), from ctbarig or any tool.\n"
    "\n"
    "options:\n"
    "  --x NAME           the x channel both curves are compared over (our name)\n"
    "  --tol NAME=3%      a channel's (or KPI's) tolerance: a fraction of the reference's peak |y|\n"
    "  --tol NAME=0.02    ... or absolute, in the channel's unit; NAME '*' sets every matched\n"
    "                     channel's; only channels and KPIs with a tolerance are checked\n"
    "  --map REF=OURS     the reference's column REF is our channel OURS; repeatable\n"
    "  --summary REF.json reference KPIs (a summary.json): KPIs named in --tol are compared\n"
    "  --out DIR          reports and plots (default: RESULT/compare, or next to a CSV RESULT)\n"
    "  --name NAME        the name in plot titles and reports (default: the result's rig)\n"
    "\n"
    "REFERENCE.csv may be delimited by ',', ';' or tabs (the most frequent in its header; with ';'\n"
    "or tabs a decimal comma is read), its cells quoted (\"name [unit]\"), its lines '#' comments.\n"
    "A reference column in another unit of the same quantity is converted to the result's: kN\n"
    "and N, m and mm, rad and deg, N-mm, N*mm, N\xc2\xb7mm, Nmm and N m, N/m and N/mm, ...; units\n"
    "that measure different things are an error.\n"
    "\n"
    "writes DIR/compare.json, DIR/junit.xml and DIR/overlay_CHANNEL.png per channel; prints the\n"
    "max and RMS error per channel. Exit status: 0 all within tolerance, 1 usage error (also: no\n"
    "--x), 2 bad or unreadable input (also: x ranges that do not overlap, a tolerance for a\n"
    "missing channel: the message names the closest column), 3 the reports could not be\n"
    "written, 4 something outside its tolerance.\n";

static int is_dir(const char *p) {
  struct stat st;
  return stat(p, &st) == 0 && S_ISDIR(st.st_mode);
}

static int mkdirs(const char *path) {
  char buf[4096];
  snprintf(buf, sizeof buf, "%s", path);
  for (char *p = buf + 1; *p; p++)
    if (*p == '/') {
      *p = '\0';
      if (mkdir(buf, 0777) && errno != EEXIST) return -1;
      *p = '/';
    }
  return mkdir(buf, 0777) && errno != EEXIST ? -1 : 0;
}

static int converted(const CmpCheck *c) { return c->reference_unit[0] && strcmp(c->reference_unit, c->unit) != 0; }

int cmp_check(const char *result_csv, const char *reference_csv, const CmpOptions *o, CmpReport *r, FILE *out,
              char *err, size_t errlen) {
  if (cmp_run(result_csv, reference_csv, o, r, err, errlen)) return -1;
  for (int i = 0; out && i < r->n; i++) {
    const CmpCheck *c = &r->check[i];
    if (c->is_kpi)
      fprintf(out, "  %-40s %s  %.6g against %.6g: error %.4g (limit %.4g)\n", c->name, c->pass ? "pass" : "FAIL",
              c->result, c->reference, c->max_err, c->limit);
    else
      fprintf(out, "  %-40s %s  max %.4g %s at %s = %.4g, RMS %.4g %s (limit %.4g %s, %zu points, %.0f %% of the range%s%s%s)\n",
              c->name, c->pass ? "pass" : "FAIL", c->max_err, c->unit, o->x, c->x_at_max, c->rms_err, c->unit,
              c->limit, c->unit, c->points, 100.0 * c->overlap, converted(c) ? "; the reference in " : "",
              converted(c) ? c->reference_unit : "", converted(c) ? ", converted" : "");
  }
  if (!o->out_dir) return 0;
  if (mkdirs(o->out_dir)) {
    snprintf(err, errlen, "%s: cannot create: %s", o->out_dir, strerror(errno));
    return CMP_WRITE_FAILED;
  }
  if (cmp_write_reports(result_csv, reference_csv, o, r, err, errlen) ||
      cmp_write_overlays(result_csv, reference_csv, o, r, err, errlen))
    return CMP_WRITE_FAILED; /* the comparison is done: what failed is writing it down */
  return 0;
}

enum { OPT_X = 300, OPT_TOL, OPT_MAP, OPT_SUMMARY, OPT_OUT, OPT_NAME };

int cmp_main(int argc, char **argv) {
  static const struct option options[] = {
      {"x", required_argument, NULL, OPT_X},         {"tol", required_argument, NULL, OPT_TOL},
      {"map", required_argument, NULL, OPT_MAP},     {"summary", required_argument, NULL, OPT_SUMMARY},
      {"out", required_argument, NULL, OPT_OUT},     {"name", required_argument, NULL, OPT_NAME},
      {"help", no_argument, NULL, 'h'},              {0}};
  CmpOptions *o = calloc(1, sizeof *o);
  CmpReport *r = calloc(1, sizeof *r);
  const char *pos[2] = {NULL, NULL}, *out = NULL, *name = NULL;
  int npos = 0, rc = EXIT_RUN, c;
  char err[1024] = "", result[4096], summary[4096], outdir[4096];
  if (!o || !r) goto done;
  argc--, argv++; /* argv[0]: "compare" */
  optind = 0;
  rc = 0;
  while (rc == 0 && (c = cli_getopt(argc, argv, options, &rc)) != -1) {
    if (c == 'h') {
      fputs(USAGE, stdout);
      goto done;
    } else if (c == OPT_X) o->x = optarg;
    else if (c == OPT_SUMMARY) o->reference_summary = optarg;
    else if (c == OPT_OUT) out = optarg;
    else if (c == OPT_NAME) name = optarg;
    else if (c == OPT_TOL) {
      if (o->ntol >= CMP_MAX) rc = cli_usage_error("compare", "at most %d --tol", CMP_MAX);
      else if (cmp_parse_tol(optarg, &o->tol[o->ntol++], err, sizeof err)) rc = cli_usage_error("compare", "%s", err);
    } else if (c == OPT_MAP) {
      if (cmp_parse_map(optarg, o, err, sizeof err)) rc = cli_usage_error("compare", "%s", err);
    } else if (c == 1 && npos < 2) pos[npos++] = optarg;
    else if (c == 1) rc = cli_usage_error("compare", "one RESULT and one REFERENCE, got also '%s'", optarg);
  }
  if (rc) goto done;
  if (npos < 2) {
    rc = cli_usage_error("compare", "needs RESULT and REFERENCE.csv");
    goto done;
  }
  if (!o->x) {
    rc = cli_usage_error("compare", "needs the x channel the curves are compared over (--x NAME)");
    goto done;
  }
  if (is_dir(pos[0])) {
    snprintf(result, sizeof result, "%s/channels.csv", pos[0]);
    snprintf(summary, sizeof summary, "%s/summary.json", pos[0]);
    o->result_summary = summary;
    snprintf(outdir, sizeof outdir, "%s/compare", pos[0]);
  } else {
    snprintf(result, sizeof result, "%s", pos[0]);
    const char *dot = strrchr(pos[0], '.');
    snprintf(outdir, sizeof outdir, "%.*s_compare", (int)(dot ? dot - pos[0] : (long)strlen(pos[0])), pos[0]);
  }
  o->out_dir = out ? out : outdir;
  o->title = name ? name : pos[0];
  printf("compare %s against %s over %s:\n", result, pos[1], o->x ? o->x : "?");
  const int checked = cmp_check(result, pos[1], o, r, stdout, err, sizeof err);
  if (checked) {
    fprintf(stderr, "ctbarig compare: %s\n", err);
    rc = checked == CMP_WRITE_FAILED ? EXIT_RUN : EXIT_INPUT;
    goto done;
  }
  printf("%s: %d of %d checks outside their tolerance; reports and plots in %s/\n", r->failed ? "FAIL" : "pass",
         r->failed, r->n, o->out_dir);
  rc = r->failed ? EXIT_TOLERANCE : 0;
done:
  free(o);
  free(r);
  return rc;
}
