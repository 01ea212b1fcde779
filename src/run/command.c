/* command.c (run): `ctbarig run RIG.yaml [options]`: its options and help, then run_rig. */
#include <stdio.h>
#include <stdlib.h>

#include "cli/cli.h"
#include "run/run.h"

static const char *const USAGE =
    "usage: ctbarig run RIG.yaml [--out DIR] [--set PATH=VALUE ...] [--quiet] [--no-compare]\n"
    "                   [--frames] [--video] [--include-root DIR]\n"
    "\n"
    "Runs the rig's test and writes its outputs to DIR.\n"
    "\n"
    "options:\n"
    "  --out DIR          output directory (default: out/RIGNAME). Written as DIR.partial and\n"
    "                     renamed to DIR when the run ends; DIR/summary.json 'status' says\n"
    "                     ok, not_settled or failed, or pass or fail for a rig with a compare\n"
    "                     block (its reports and overlay plots in DIR/compare/; a rig with\n"
    "                     one that failed or did not settle first gets a failing JUnit case\n"
    "                     in DIR/compare/junit.xml). not_settled names the point, its input\n"
    "                     and the residual that failed.\n"
    "  --set PATH=VALUE   override a value of the rig file before validation; repeatable.\n"
    "                     PATH is dotted: map keys, list indexes from 0, or the 'name' of a\n"
    "                     list item, e.g. --set model.beams.beam.elements=16\n"
    "                     --set model.beams.0.to=[500,0,0] --set test.step=0.0005\n"
    "                     Every part of PATH but the last must exist.\n"
    "  --quiet            no progress line (where the run is: 'point 17/41, travel +23.4 mm,\n"
    "                     settling'), no warnings on stderr\n"
    "  --include-root DIR every !include of the rig file (after symbolic links and ..) must be\n"
    "                     inside DIR: for rig files one does not trust, e.g. in CI\n"
    "  --no-compare       skip the rig's compare block (for studies that change the model)\n"
    "  --frames           render the rig (OpenGL, off-screen) to DIR/frames/frame_000001.png ...:\n"
    "                     one frame per recorded row (per quasi-static point), or at the rig's\n"
    "                     render: fps of simulated time; size, camera, deformation scale and\n"
    "                     background from its render: block; also frames/contact_sheet.png\n"
    "                     (up to six key frames, labelled with their simulated time)\n"
    "  --video            --frames and frames/video.mp4 (ffmpeg, if on PATH; render: fps\n"
    "                     frames/s, or 10 for one frame per point); without ffmpeg a warning\n"
    "                     on stderr and in run.log, not a failure\n"
    "\n"
    "outputs in DIR:\n"
    "  channels.csv       one column per channel, header 'name [unit]'\n"
    "  summary.json       rig, status, kpi (name -> number), units, solver settings, settle\n"
    "                     test, steps, wall time\n"
    "  run.log            what the run did\n"
    "  plots/             the rig's plots (outputs: plots:, or its test type's), PNG and SVG\n"
    "  frames/            with --frames: frame_000001.png ... (the rig rendered, 1280 x 720),\n"
    "                     contact_sheet.png; with --video also video.mp4\n"
    "\n"
    "Exit status: 0 ok (or pass), 1 usage error, 2 invalid rig file (nothing is written), 3 the run\n"
    "failed or did not settle, or DIR could not be used or written, 4 the run is outside the\n"
    "tolerance of the rig's reference (its compare: block).\n";

enum { OPT_OUT = CLI_OPT_OWN, OPT_NO_COMPARE, OPT_FRAMES, OPT_VIDEO };

int run_main(int argc, char **argv) {
  static const struct option options[] = {CLI_RIG_OPTIONS,
                                          {"out", required_argument, NULL, OPT_OUT},
                                          {"no-compare", no_argument, NULL, OPT_NO_COMPARE},
                                          {"frames", no_argument, NULL, OPT_FRAMES},
                                          {"video", no_argument, NULL, OPT_VIDEO},
                                          {0}};
  CliRig r = {0};
  RunOptions o = {0};
  int rc = 0, c;
  optind = 0;
  while ((c = cli_rig_getopt(&r, argc, argv, options, USAGE, &rc)) != -1) {
    if (c == OPT_OUT) o.out = optarg;
    else if (c == OPT_NO_COMPARE) o.no_compare = 1;
    else if (c == OPT_FRAMES) o.frames = 1;
    else if (c == OPT_VIDEO) o.frames = o.video = 1;
    else if (c == 1) rc = cli_usage_error(argv[0], "more than one rig file ('%s' and '%s')", r.rig, optarg);
  }
  if (r.help) {
    free(r.sets);
    return 0;
  }
  o.quiet = r.quiet;
  o.sets = r.sets, o.nset = r.nset;
  Model *m = rc ? NULL : cli_load_model(&r);
  if (rc == 0) rc = m ? run_rig(&o, m) : EXIT_INPUT;
  model_free(m);
  free(r.sets);
  return rc;
}
