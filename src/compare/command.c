/* command.c (compare): `ctbarig compare RESULT REFERENCE.csv [options]` and the comparison a
 * rig's `compare:` block asks for after a run: both end here, in cmp_check(). */
#include "compare/command.h"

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
    "writes DIR/compare.json, DIR/junit.xml and DIR/overlay_CHANNEL.png per channel; prints the\n"
    "max and RMS error per channel. Exit status: 0 all within tolerance, 1 usage error, 2 bad or\n"
    "unreadable input (also: x ranges that do not overlap, a tolerance for a missing channel),\n"
    "3 something outside its tolerance.\n";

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

int cmp_check(const char *result_csv, const char *reference_csv, const CmpOptions *o, CmpReport *r, FILE *out,
              char *err, size_t errlen) {
  if (cmp_run(result_csv, reference_csv, o, r, err, errlen)) return -1;
  for (int i = 0; out && i < r->n; i++) {
    const CmpCheck *c = &r->check[i];
    if (c->is_kpi)
      fprintf(out, "  %-40s %s  %.6g against %.6g: error %.4g (limit %.4g)\n", c->name, c->pass ? "pass" : "FAIL",
              c->result, c->reference, c->max_err, c->limit);
    else
      fprintf(out, "  %-40s %s  max %.4g %s at %s = %.4g, RMS %.4g %s (limit %.4g %s, %zu points, %.0f %% of the range)\n",
              c->name, c->pass ? "pass" : "FAIL", c->max_err, c->unit, o->x, c->x_at_max, c->rms_err, c->unit,
              c->limit, c->unit, c->points, 100.0 * c->overlap);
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

int cmp_main(int argc, char **argv) {
  CmpOptions *o = calloc(1, sizeof *o);
  CmpReport *r = calloc(1, sizeof *r);
  const char *pos[2] = {NULL, NULL}, *out = NULL, *name = NULL;
  int npos = 0, rc = 1;
  char err[1024] = "", result[4096], summary[4096], outdir[4096];
  if (!o || !r) goto done;
  for (int i = 2; i < argc; i++) {
    const char *a = argv[i];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      fputs(USAGE, stdout);
      rc = 0;
      goto done;
    }
    const int takes = !strcmp(a, "--x") || !strcmp(a, "--tol") || !strcmp(a, "--map") || !strcmp(a, "--summary") ||
                      !strcmp(a, "--out") || !strcmp(a, "--name");
    if (takes && i + 1 >= argc) {
      fprintf(stderr, "ctbarig compare: %s needs a value\n", a);
      goto done;
    }
    if (!strcmp(a, "--x")) o->x = argv[++i];
    else if (!strcmp(a, "--summary")) o->reference_summary = argv[++i];
    else if (!strcmp(a, "--out")) out = argv[++i];
    else if (!strcmp(a, "--name")) name = argv[++i];
    else if (!strcmp(a, "--tol")) {
      if (o->ntol >= CMP_MAX || cmp_parse_tol(argv[++i], &o->tol[o->ntol++], err, sizeof err)) {
        fprintf(stderr, "ctbarig compare: %s\n", err[0] ? err : "too many --tol");
        goto done;
      }
    } else if (!strcmp(a, "--map")) {
      if (cmp_parse_map(argv[++i], o, err, sizeof err)) {
        fprintf(stderr, "ctbarig compare: %s\n", err);
        goto done;
      }
    } else if (a[0] == '-' && a[1]) {
      fprintf(stderr, "ctbarig compare: unknown option '%s'\n(see 'ctbarig compare --help')\n", a);
      goto done;
    } else if (npos < 2) {
      pos[npos++] = a;
    } else {
      fprintf(stderr, "ctbarig compare: one RESULT and one REFERENCE, got more\n");
      goto done;
    }
  }
  if (npos < 2) {
    fprintf(stderr, "ctbarig compare: need RESULT and REFERENCE.csv\n(see 'ctbarig compare --help')\n");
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
  if (cmp_check(result, pos[1], o, r, stdout, err, sizeof err)) {
    fprintf(stderr, "ctbarig compare: %s\n", err);
    rc = 2;
    goto done;
  }
  printf("%s: %d of %d checks outside their tolerance; reports and plots in %s/\n", r->failed ? "FAIL" : "pass",
         r->failed, r->n, o->out_dir);
  rc = r->failed ? 3 : 0;
done:
  free(o);
  free(r);
  return rc;
}
