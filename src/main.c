/* main.c: the ctbarig command line: dispatches to the subcommands, each with its own options
 * and --help (src/cli/: check, section, export-ccx; src/run/: run; src/compare/command.c:
 * compare; src/study/command.c: study). Exit codes are in cli/cli.h. */
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"
#include "compare/command.h"
#include "study/study.h"

static const char *const USAGE =
    "usage: ctbarig COMMAND [options]\n"
    "\n"
    "Headless multibody test rig for twist-beam rear axles (coupled torsion beam axles).\n"
    "\n"
    "commands:\n"
    "  run RIG.yaml     run the rig's test and write its outputs (see 'ctbarig run --help')\n"
    "  check RIG.yaml   validate the rig file (and --set overrides) without running it\n"
    "  section RIG.yaml print the properties of every profile and of every torsion-beam element\n"
    "  export-ccx RIG.yaml DIR [--mesh-size MM] [--modes N] [--nlgeom] [--run]\n"
    "                   the rig as a CalculiX deck (the torsion beam as shells, or a CTBA's\n"
    "                   whole axle); --run runs ccx and prints its result beside ctbarig's\n"
    "                   (see 'ctbarig export-ccx --help')\n"
    "  compare RESULT REFERENCE.csv --x NAME --tol NAME=TOL ...\n"
    "                   a run (or CSV) against reference curves: max and RMS error per\n"
    "                   channel, overlay plots, compare.json, junit.xml (see 'ctbarig compare --help')\n"
    "  study STUDY.yaml [--out DIR] [--jobs N] [--shard I/N] [--slurm] ...\n"
    "                   a design study: every design of the study file through its rigs, in\n"
    "                   parallel; results.csv, sensitivities, plots, optimisation (see\n"
    "                   'ctbarig study --help'); 'study merge DIR... --out DIR' merges shards\n"
    "  help             this text (also --help); 'ctbarig COMMAND --help': a command's options\n"
    "  --version        ctbarig's version and git revision, and its libraries' versions\n"
    "\n"
    "Rig files are YAML in mm, N, N mm, deg, kg, s and MPa; see README.md for every key.\n"
    "Exit status (every command): 0 success, 1 usage error, 2 invalid input (rig file, reference,\n"
    "study file), 3 the run failed or did not settle, or its outputs could not be written,\n"
    "4 outside the tolerance of the reference (run with a compare: block, compare).\n";

/* The subcommands; each takes its own argv (argv[0] its name). */
static const struct {
  const char *name;
  int (*main)(int argc, char **argv);
} COMMANDS[] = {
    {"run", run_main}, {"check", cli_check}, {"section", cli_section}, {"export-ccx", cli_export_ccx},
};

int main(int argc, char **argv) {
  if (argc < 2) return cli_usage_error(NULL, "no command given");
  const char *command = argv[1];
  if (!strcmp(command, "--help") || !strcmp(command, "-h") || !strcmp(command, "help")) {
    fputs(USAGE, stdout);
    return 0;
  }
  if (!strcmp(command, "--version") || !strcmp(command, "version")) return cli_version();
  if (!strcmp(command, "compare")) return cmp_main(argc, argv); /* these two take the whole argv */
  if (!strcmp(command, "study")) return study_main(argc, argv);
  for (size_t i = 0; i < sizeof COMMANDS / sizeof COMMANDS[0]; i++)
    if (!strcmp(command, COMMANDS[i].name)) return COMMANDS[i].main(argc - 1, argv + 1);
  static const char *const names[] = {"run", "check", "section", "export-ccx", "compare", "study", "help", "version", NULL};
  const char *near = cli_nearest(command[0] == '-' && command[1] == '-' ? command + 2 : command, names);
  if (near) return cli_usage_error(NULL, "unknown command '%s' (did you mean '%s'?)", command, near);
  return cli_usage_error(NULL, "unknown command '%s'", command);
}
