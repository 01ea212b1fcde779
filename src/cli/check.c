/* check.c (cli): `ctbarig check RIG.yaml`: every validation `run` makes before it simulates
 * (the rig file, the overrides, a compare block's files), without running. */
#include <stdio.h>
#include <stdlib.h>

#include "cli/cli.h"

static const char *const USAGE =
    "usage: ctbarig check RIG.yaml [--set PATH=VALUE ...] [--include-root DIR] [--no-compare] [--quiet]\n"
    "\n"
    "Validates the rig file as 'ctbarig run' does before it simulates: the YAML, every key and\n"
    "value, the --set overrides and the files of the rig's compare: block; prints\n"
    "'RIG.yaml: ok (N bodies, M beam elements)'. Nothing is written.\n"
    "\n"
    "options:\n"
    "  --set PATH=VALUE   override a value of the rig file before validation; repeatable\n"
    "                     (see 'ctbarig run --help')\n"
    "  --include-root DIR every !include of the rig file must be inside DIR\n"
    "  --no-compare       do not check the compare block's files\n"
    "  --quiet            no warnings\n"
    "\n"
    "Exit status: 0 valid, 1 usage error, 2 invalid rig file (one line FILE:LINE:COL: what).\n";

enum { OPT_NO_COMPARE = CLI_OPT_OWN };

int cli_check(int argc, char **argv) {
  static const struct option options[] = {CLI_RIG_OPTIONS, {"no-compare", no_argument, NULL, OPT_NO_COMPARE}, {0}};
  CliRig r = {0};
  int no_compare = 0, rc = 0, c;
  optind = 0;
  while ((c = cli_rig_getopt(&r, argc, argv, options, USAGE, &rc)) != -1) {
    if (c == OPT_NO_COMPARE) no_compare = 1;
    else if (c == 1) rc = cli_usage_error(argv[0], "one rig file, got '%s' and '%s'", r.rig, optarg);
  }
  if (r.help) {
    free(r.sets);
    return 0;
  }
  Model *m = rc ? NULL : cli_load_model(&r);
  if (rc == 0 && !m) rc = EXIT_INPUT;
  else if (m && m->compare.enabled && !no_compare && !cli_compare_files_ok(m))
    rc = EXIT_INPUT; /* what run refuses before it simulates, check refuses too */
  else if (m) printf("%s: ok (%d bodies, %d beam elements)\n", r.rig, m->nbody, m->nelem);
  model_free(m);
  free(r.sets);
  return rc;
}
