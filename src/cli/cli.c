/* cli.c: the command-line parts every subcommand shares (see cli.h): usage errors, getopt_long
 * with did-you-mean for options, loading a rig with its overrides. */
#include "cli/cli.h"

#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "spec/spec.h"
#include "util/file.h"

int cli_usage_error(const char *command, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fprintf(stderr, "ctbarig%s%s: ", command ? " " : "", command ? command : "");
  vfprintf(stderr, fmt, ap);
  fprintf(stderr, "\n(see 'ctbarig%s%s --help')\n", command ? " " : "", command ? command : "");
  va_end(ap);
  return EXIT_USAGE;
}

const char *cli_nearest(const char *word, const char *const *candidates) {
  const char *best = NULL;
  int best_d = INT_MAX;
  const int lw = (int)strlen(word), limit = lw / 3 > 2 ? lw / 3 : 2;
  for (const char *const *c = candidates; *c; c++) {
    const int lc = (int)strlen(*c), d = spec_edit_distance(word, *c);
    if (d <= limit && d < (lw > lc ? lw : lc) && d < best_d) best = *c, best_d = d;
  }
  return best;
}

/* The options that belong to one command only, for "--modes is an option of export-ccx". */
static const struct {
  const char *command;
  const char *const options[8];
} OWNED[] = {
    {"export-ccx", {"mesh-size", "modes", "nlgeom", "run", NULL}},
    {"run", {"out", "frames", "video", "no-compare", NULL}},
    {"compare", {"x", "tol", "map", "summary", "name", NULL}},
    {"study", {"jobs", "shard", "slurm", "keep-runs", "verify-fe", NULL}},
};

/* The names of longopts as a NULL-terminated list (at most cap - 1). */
static void names_of(const struct option *longopts, const char **names, int cap) {
  int n = 0;
  for (const struct option *o = longopts; o->name && n + 1 < cap; o++) names[n++] = o->name;
  names[n] = NULL;
}

static int unknown_option(const char *command, const char *arg, const struct option *longopts) {
  if (strncmp(arg, "--", 2) != 0) return cli_usage_error(command, "unknown option '%s'", arg);
  char name[64];
  snprintf(name, sizeof name, "%.*s", (int)strcspn(arg + 2, "="), arg + 2);
  const char *names[32];
  names_of(longopts, names, 32);
  int prefixed = 0;
  for (int i = 0; names[i]; i++) prefixed += name[0] && strncmp(names[i], name, strlen(name)) == 0;
  for (const struct option *o = longopts; o->name; o++)
    if (!strcmp(o->name, name) && o->has_arg == no_argument && strchr(arg, '='))
      return cli_usage_error(command, "--%s takes no value", name);
  if (prefixed > 1) return cli_usage_error(command, "option '%s' is ambiguous (it begins several options)", arg);
  for (size_t c = 0; c < sizeof OWNED / sizeof OWNED[0]; c++) {
    if (strcmp(OWNED[c].command, command) == 0) continue;
    for (const char *const *o = OWNED[c].options; *o; o++)
      if (strcmp(*o, name) == 0) {
        int ours = 0;
        for (int i = 0; names[i]; i++) ours |= strcmp(names[i], name) == 0;
        if (!ours) return cli_usage_error(command, "--%s is an option of %s", name, OWNED[c].command);
      }
  }
  const char *near = cli_nearest(name, names);
  if (near) return cli_usage_error(command, "unknown option '%s' (did you mean '--%s'?)", arg, near);
  return cli_usage_error(command, "unknown option '%s'", arg);
}

int cli_getopt(int argc, char **argv, const struct option *longopts, int *rc) {
  static int ended; /* getopt_long saw "--" (or the end): the rest are positional */
  *rc = 0;
  opterr = 0;
  if (optind == 0) ended = 0;
  if (ended) {
    if (optind >= argc) return -1;
    optarg = argv[optind++];
    return 1;
  }
  /* "-": positional arguments in order (as 1), whatever POSIXLY_CORRECT says; ":": a missing
   * value is ':' (not '?'); h: -h. */
  const int c = getopt_long(argc, argv, "-:h", longopts, NULL);
  if (c == -1) {
    ended = 1;
    if (optind <= 0 || optind >= argc) return -1;
    optarg = argv[optind++]; /* after "--": positional, whatever they look like */
    return 1;
  }
  const char *arg = optind - 1 < argc && optind > 0 ? argv[optind - 1] : "?";
  if (c == ':') {
    *rc = cli_usage_error(argv[0], "%s needs a value", arg);
    return -1;
  }
  if (c == '?') {
    if (strncmp(arg, "--", 2) == 0) *rc = unknown_option(argv[0], arg, longopts);
    else *rc = cli_usage_error(argv[0], "unknown option '-%c'", optopt > 0 && optopt < 128 ? optopt : '?');
    return -1;
  }
  return c;
}

/* Takes getopt's c (and its value) if it is a rig option or the first positional argument
 * (the rig file): 1, 0 when it is not one, -1 out of memory. argc bounds the --set list. */
static int rig_option(CliRig *r, int c, char *value, int argc) {
  switch (c) {
    case CLI_OPT_SET:
      if (!r->sets && !(r->sets = calloc((size_t)argc, sizeof *r->sets))) return -1;
      r->sets[r->nset++] = value;
      return 1;
    case CLI_OPT_INCLUDE_ROOT: r->include_root = value; return 1;
    case CLI_OPT_QUIET: r->quiet = 1; return 1;
    case 1:
      if (r->rig) return 0; /* a second positional argument: the command's own */
      r->rig = value;
      return 1;
    default: return 0;
  }
}

int cli_rig_getopt(CliRig *r, int argc, char **argv, const struct option *longopts, const char *usage, int *rc) {
  while (*rc == 0) {
    const int c = cli_getopt(argc, argv, longopts, rc);
    if (c == -1) {
      if (*rc == 0 && !r->rig) *rc = cli_usage_error(argv[0], "needs a rig file");
      return -1;
    }
    if (c == 'h') {
      fputs(usage, stdout);
      r->help = 1;
      return -1;
    }
    const int taken = rig_option(r, c, optarg, argc);
    if (taken < 0) *rc = EXIT_RUN;
    else if (!taken) return c;
  }
  return -1;
}

Model *cli_load_model(const CliRig *r) {
  SpecError err;
  Spec *spec = spec_load_in(r->rig, r->include_root, &err);
  if (!spec) {
    fprintf(stderr, "%s\n", err.msg);
    return NULL;
  }
  int rc = spec_apply_sets(spec, "set", &err);
  for (int i = 0; rc == 0 && i < r->nset; i++) rc = spec_set(spec, r->sets[i], &err);
  if (rc) {
    fprintf(stderr, "%s\n", err.msg);
    spec_free(spec);
    return NULL;
  }
  Model *m = model_compile(spec, &err);
  if (!m) fprintf(stderr, "%s\n", err.msg);
  for (int i = 0; m && !r->quiet && i < m->nwarning; i++) fprintf(stderr, "%s\n", m->warning[i]); /* FILE:LINE:COL: warning: */
  spec_free(spec);
  return m;
}

int cli_compare_files_ok(const Model *m) {
  const ModelCompare *k = &m->compare;
  char why[128];
  if (file_check(k->reference, why, sizeof why)) {
    fprintf(stderr, "%scannot read the reference '%s': %s\n", k->reference_at, k->reference, why);
    return 0;
  }
  if (k->summary[0] && file_check(k->summary, why, sizeof why)) {
    fprintf(stderr, "%scannot read the reference summary '%s': %s\n", k->summary_at, k->summary, why);
    return 0;
  }
  return 1;
}
