/* section.c (cli): `ctbarig section RIG.yaml`: what the section calculator made of every
 * profile of the rig and of every element of its torsion beams, with units. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli/cli.h"
#include "model/profile.h"

static const char *const USAGE =
    "usage: ctbarig section RIG.yaml [--set PATH=VALUE ...] [--include-root DIR] [--quiet]\n"
    "\n"
    "Prints the properties of every profile of the rig (area, centroid, second moments, St-Venant\n"
    "and warping constants, shear centre) and, per element of every torsion beam, its length,\n"
    "EA, equivalent GJ, EIyy, EIzz, vertical stiffness, centroid and shear centre, in mm, N and\n"
    "N m^2, and its large-twist constants (r0^2, beta_y, beta_z, I_n). Nothing is written.\n"
    "\n"
    "options:\n"
    "  --set PATH=VALUE   override a value of the rig file; repeatable (see 'ctbarig run --help')\n"
    "  --include-root DIR every !include of the rig file must be inside DIR\n"
    "  --quiet            no warnings\n"
    "\n"
    "Exit status: 0 printed, 1 usage error, 2 invalid rig file or profile.\n";

/* `ctbarig section`: what the section calculator made of the profiles and beams. */
static int print_sections(const Model *m) {
  for (int i = 0; i < m->nprofile; i++) {
    ProfileProps pp;
    char msg[256];
    if (profile_props(&m->profile[i].profile, &pp, msg, sizeof msg)) {
      fprintf(stderr, "ctbarig: profile %s: %s\n", m->profile[i].name, msg);
      return EXIT_INPUT;
    }
    profile_print(stdout, m->profile[i].name, &m->profile[i].profile, &pp);
    printf("\n");
  }
  for (int b = 0; b < m->nbeam; b++) {
    const ModelBeam *beam = &m->beam[b];
    char wt[160];
    printf("beam %s: L = %.6g mm, %d elements, %s%s%s%s\n", beam->name, beam->length * 1e3, beam->elements,
           beam->theory_eb ? "Euler-Bernoulli" : "Timoshenko", beam->thin_walled ? ", warping " : "",
           beam->thin_walled ? model_warping_text(beam, wt, sizeof wt) : "",
           beam->thin_walled && beam->free_edge_J ? ", J with the free-edge correction" : "");
    if (beam->thin_walled)
      printf("  torsion stiffness of the whole beam: %.6g N m/deg with warping as modelled, %.6g N m/deg "
             "St-Venant only (x %.4f)\n",
             beam->torsion_Nm_rad * M_PI / 180, beam->torsion_free_Nm_rad * M_PI / 180,
             beam->torsion_Nm_rad / beam->torsion_free_Nm_rad);
    printf("  %4s %10s %12s %12s %12s %12s %12s %10s %10s %10s %10s\n", "elem", "L [mm]", "EA [N]",
           "GJeq [N m2]", "EIyy [N m2]", "EIzz [N m2]", "kz [N/mm]", "yc [mm]", "zc [mm]", "ys [mm]", "zs [mm]");
    for (int e = beam->first_elem; e < beam->first_elem + beam->elements; e++) {
      const BeamElement *el = &m->elem[e];
      const double L = el->L;
      printf("  %4d %10.4g %12.6g %12.6g %12.6g %12.6g %12.6g %10.4g %10.4g %10.4g %10.4g\n",
             e - beam->first_elem, L * 1e3, el->k[0] * L, el->k[3] * L, el->k[4] * L, el->k[5] * L,
             el->k[2] * 1e-3, el->centroid[0] * 1e3,
             el->centroid[1] * 1e3, el->shear_centre[0] * 1e3, el->shear_centre[1] * 1e3);
    }
    if (beam->thin_walled && beam->large_twist) {
      printf("  large twist (src/model/section_wagner.c): r0^2 = int r^2 dA / A about the shear centre, beta_y, "
             "beta_z, I_n\n  %4s %12s %12s %12s %14s\n", "elem", "r0^2 [mm2]", "beta_y [mm]", "beta_z [mm]",
             "I_n [mm6]");
      for (int e = beam->first_elem; e < beam->first_elem + beam->elements; e++) {
        const BeamElement *el = &m->elem[e];
        printf("  %4d %12.6g %12.6g %12.6g %14.6g\n", e - beam->first_elem, el->wagner_r0sq * 1e6,
               el->wagner_beta[0] * 1e3, el->wagner_beta[1] * 1e3, el->wagner_EIn / beam->E * 1e18);
      }
    }
  }
  return 0;
}

int cli_section(int argc, char **argv) {
  static const struct option options[] = {CLI_RIG_OPTIONS, {0}};
  CliRig r = {0};
  int rc = 0, c;
  optind = 0;
  while ((c = cli_rig_getopt(&r, argc, argv, options, USAGE, &rc)) != -1) {
    if (c == 1) rc = cli_usage_error(argv[0], "one rig file, got '%s' and '%s'", r.rig, optarg);
  }
  if (r.help) {
    free(r.sets);
    return 0;
  }
  Model *m = rc ? NULL : cli_load_model(&r);
  if (rc == 0) rc = m ? print_sections(m) : EXIT_INPUT;
  model_free(m);
  free(r.sets);
  return rc;
}
