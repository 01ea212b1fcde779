/* ctba_ccx_check.h: what the two whole-CTBA CalculiX tests (test_ctba_ccx.c, linear, and
 * test_ctba_ccx_nlgeom.c) both check besides the KPIs. */
#ifndef CTBARIG_TESTS_CTBA_CCX_CHECK_H
#define CTBARIG_TESTS_CTBA_CCX_CHECK_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "ccx/export_ccx_ctba.h"
#include "rig_run.h"

/* The deck of model m (mesh size h, m; linear or NLGEOM) written twice into memory: the same
 * bytes both times, and a deck of its kind (NLGEOM: no *RIGID BODY). x is the caller's (large). */
static inline int ccx_ctba_same_bytes(const Model *m, double h, int nlgeom, CcxCtbaExport *x) {
  char *buf[2] = {0, 0};
  size_t len[2] = {0, 0};
  char err[256];
  int ok = 1;
  for (int i = 0; i < 2 && ok; i++) {
    FILE *f = open_memstream(&buf[i], &len[i]);
    ok = f && export_ccx_ctba_job(m, h, nlgeom, x, err, sizeof err) == 0 &&
         ccx_write_ctba(f, &x->job, NULL, err, sizeof err) == 0;
    if (f) fclose(f);
  }
  ok = ok && len[0] == len[1] && len[0] > 0 && memcmp(buf[0], buf[1], len[0]) == 0 &&
       (strstr(buf[0], "*STEP, NLGEOM") != NULL) == (nlgeom != 0) &&
       (!nlgeom || strstr(buf[0], "*RIGID BODY") == NULL);
  free(buf[0]), free(buf[1]);
  return ok;
}

/* The decks have no bump stops: the rig's must stay out of contact at every point. */
static inline void ccx_ctba_check_no_bump_stop(const Channels *ch) {
  for (size_t r = 0; r < ch->rows; r++) {
    CHECK(rig_channel(ch, r, "bump_stop_L_force") == 0.0);
    CHECK(rig_channel(ch, r, "bump_stop_R_force") == 0.0);
  }
}

#endif
