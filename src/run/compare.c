/* compare.c (run): the rig's compare: block after its run, through the same comparison as
 * `ctbarig compare` (cmp_check): its reports and overlays into DIR.partial/compare/. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compare/command.h"
#include "run/run.h"

/* The rig's compare block against the run being written in `dir` (its channels.csv; its
 * summary.json is written after this, so the KPIs go to a scratch file for the comparison). */
int run_compare(const Model *m, const char *dir, const KpiSet *kpi, CmpReport *r, FILE *log, char *err,
                       size_t errlen) {
  const ModelCompare *k = &m->compare;
  CmpOptions *o = calloc(1, sizeof *o);
  char csv[4096], out[4096], kpis[4096];
  if (!o) {
    snprintf(err, errlen, "out of memory");
    return -1;
  }
  o->x = k->x;
  o->nmap = k->nmap;
  for (int i = 0; i < k->nmap; i++) {
    snprintf(o->map_ref[i], CMP_NAME, "%s", k->map_ref[i]);
    snprintf(o->map_res[i], CMP_NAME, "%s", k->map_res[i]);
  }
  o->ntol = k->ntol;
  for (int i = 0; i < k->ntol; i++) {
    snprintf(o->tol[i].name, CMP_NAME, "%s", k->tol_name[i]);
    o->tol[i].relative = k->tol_relative[i];
    o->tol[i].value = k->tol_value[i];
  }
  snprintf(csv, sizeof csv, "%s/channels.csv", dir);
  snprintf(out, sizeof out, "%s/compare", dir);
  snprintf(kpis, sizeof kpis, "%s/kpi.json", dir);
  int rc = 0;
  if (k->summary[0]) { /* the run's KPIs as a summary the comparison can read */
    FILE *f = fopen(kpis, "w");
    rc = f ? 0 : CMP_WRITE_FAILED;
    if (f) {
      fprintf(f, "{\"kpi\": {");
      for (int i = 0; i < kpi->n; i++) fprintf(f, "%s\"%s\": %.17g", i ? ", " : "", kpi->kpi[i].name, kpi->kpi[i].value);
      fprintf(f, "}}\n");
      rc = output_fclose(f, kpis, err, errlen) ? CMP_WRITE_FAILED : 0;
    } else {
      snprintf(err, errlen, "%.900s: cannot write: %s", kpis, strerror(errno));
    }
    o->result_summary = kpis;
    o->reference_summary = k->summary;
  }
  o->out_dir = out;
  o->title = m->rig;
  char final[4200];
  const size_t n = strlen(dir);
  if (n > 8 && !strcmp(dir + n - 8, ".partial")) { /* where the file is once the run is committed */
    snprintf(final, sizeof final, "%.*s/channels.csv", (int)(n - 8), dir);
    o->result_name = final;
  }
  fprintf(log, "compare against %s over %s:\n", k->reference, k->x);
  if (rc == 0) rc = cmp_check(csv, k->reference, o, r, log, err, errlen);
  if (rc == -1) { /* its message without the word: it is the comparison's */
    char what[1024];
    snprintf(what, sizeof what, "%s", err);
    snprintf(err, errlen, "compare: %.1000s", what);
  }
  if (rc == 0) fprintf(log, "compare: %s, %d of %d checks outside their tolerance\n", r->failed ? "FAIL" : "pass", r->failed, r->n);
  if (k->summary[0]) remove(kpis);
  free(o);
  return rc;
}

