/* command.h (compare): the compare command and the check a rig's compare block runs. */
#ifndef CTBARIG_COMPARE_COMMAND_H
#define CTBARIG_COMPARE_COMMAND_H

#include <stdio.h>

#include "compare/compare.h"

/* cmp_run, then (when o->out_dir) the reports and overlay plots; one line per check to out
 * (may be NULL). 0 when it compared (see r->failed), -1 with err when it could not. */
int cmp_check(const char *result_csv, const char *reference_csv, const CmpOptions *o, CmpReport *r, FILE *out,
              char *err, size_t errlen);

/* `ctbarig compare ...` (argv[1] is "compare"); returns the exit status. */
int cmp_main(int argc, char **argv);

#endif
