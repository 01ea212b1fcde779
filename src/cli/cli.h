/* cli.h: what every ctbarig subcommand shares on the command line: the exit codes, usage
 * errors, getopt_long with did-you-mean for options, loading a rig with its overrides, and
 * the subcommands main.c dispatches to (each with its own options and --help). */
#ifndef CTBARIG_CLI_H
#define CTBARIG_CLI_H

#include <getopt.h>

#include "model/model.h"

/* Exit codes, the same for every command (README "Exit status"). */
#define EXIT_USAGE 1     /* the command line is wrong (unknown option, missing value, ...) */
#define EXIT_INPUT 2     /* an input file (rig, reference, study) or a value in it is wrong */
#define EXIT_RUN 3       /* the run failed, did not settle, or its outputs could not be written */
#define EXIT_TOLERANCE 4 /* the run (or comparison) is complete but outside its reference's tolerance */

/* "ctbarig COMMAND: MESSAGE\n(see 'ctbarig COMMAND --help')" on stderr; returns EXIT_USAGE. */
int cli_usage_error(const char *command, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* The option values of the rig options (getopt_long's val) and their entries; a command's
 * own options take values from CLI_OPT_OWN. */
enum { CLI_OPT_SET = 256, CLI_OPT_INCLUDE_ROOT, CLI_OPT_QUIET, CLI_OPT_OWN };
#define CLI_RIG_OPTIONS                                                                                    \
  {"set", required_argument, NULL, CLI_OPT_SET}, {"include-root", required_argument, NULL, CLI_OPT_INCLUDE_ROOT}, \
      {"quiet", no_argument, NULL, CLI_OPT_QUIET}, {"help", no_argument, NULL, 'h'}

/* The closest of `candidates` (NULL-terminated) to `word` by edit distance, as the rig keys'
 * "did you mean" (spec_edit_distance: within max(2, len/3) edits, not a complete rewrite), or
 * NULL. */
const char *cli_nearest(const char *word, const char *const *candidates);

/* getopt_long over a subcommand's argv (argv[0] its name, e.g. "run"): each option as
 * getopt_long returns it, 1 for each positional argument (in order, in optarg), -1 at the
 * end. An unknown option, a missing value or an ambiguous abbreviation prints one usage line
 * ("unknown option '--ot' (did you mean '--out'?)", or "--modes is an option of export-ccx")
 * and ends the loop with *rc = EXIT_USAGE. Call with optind = 0 before the first call. */
int cli_getopt(int argc, char **argv, const struct option *longopts, int *rc);

/* Options shared by the commands that read a rig file. */
typedef struct {
  const char *rig;
  const char *include_root; /* --include-root: every !include must be inside it */
  const char **sets;        /* --set PATH=VALUE, in order */
  int nset;
  int quiet;
  int help; /* --help was given: its usage is printed, the command exits 0 */
} CliRig;

/* cli_getopt for a command that reads a rig file: takes the rig options (--set,
 * --include-root, --quiet) and the first positional argument (the rig file) into r and returns
 * only the command's own options and positionals; -1 at the end (*rc EXIT_USAGE when there is
 * no rig file), after --help (usage printed, r->help set, *rc 0) or with *rc set by an error
 * (out of memory: EXIT_RUN). Returns -1 at once while *rc is not 0, so a command sets *rc to
 * end the loop. Call with optind = 0 before the first call. */
int cli_rig_getopt(CliRig *r, int argc, char **argv, const struct option *longopts, const char *usage, int *rc);

/* The rig file with the rig's own set: list and the --set overrides, compiled; NULL after
 * printing the one-line error (exit EXIT_INPUT). Warnings go to stderr unless quiet. */
Model *cli_load_model(const CliRig *r);

/* A compare block's files must be readable before a run starts: 1, or 0 after the message. */
int cli_compare_files_ok(const Model *m);

/* The subcommands: argv[0] is the command's name. Each returns an exit code. */
int cli_check(int argc, char **argv);
int cli_section(int argc, char **argv);
int cli_export_ccx(int argc, char **argv);
int run_main(int argc, char **argv); /* src/run/command.c */

/* `ctbarig --version`: the project's version and git revision, the libraries'. */
int cli_version(void);

#endif
