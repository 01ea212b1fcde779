/* wheel_channels.c: the K&C rig's wheel, force-element and beam channels (see the header). */
#include "channels/wheel_channels.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define RAD2DEG (180.0 / M_PI)

static const char *short_name(const char *name) {
  const char *dot = strchr(name, '.');
  return dot ? dot + 1 : name;
}

static void add(Channels *ch, const char *prefix, const char *what, const char *unit, double scale) {
  char buf[160];
  snprintf(buf, sizeof buf, "%s%s", prefix, what);
  channels_add(ch, buf, unit, scale);
}

int wheel_channels_add(const Model *m, Channels *ch, WheelChannels *wc) {
  static const struct { const char *name, *unit; double scale; } defs[WC_FIXED] = {
      {"wheel_centre_z_L", "mm", 1e3},
      {"wheel_centre_z_R", "mm", 1e3},
      {"roll_angle", "deg", RAD2DEG},
      {"actuator_force_L", "N", 1.0},
      {"actuator_force_R", "N", 1.0},
      {"roll_torque", "N m", 1.0},
      {"trailing_arm_axial_force_L", "N", 1.0},
      {"trailing_arm_axial_force_R", "N", 1.0},
      {"toe_L", "deg", RAD2DEG},
      {"toe_R", "deg", RAD2DEG},
      {"camber_L", "deg", RAD2DEG},
      {"camber_R", "deg", RAD2DEG},
      {"track_change", "mm", 1e3},
      {"wheel_centre_x_L", "mm", 1e3},
      {"wheel_centre_x_R", "mm", 1e3}};
  wc->first = ch->nchan;
  for (int i = 0; i < WC_FIXED; i++) channels_add(ch, defs[i].name, defs[i].unit, defs[i].scale);
  wc->force0 = ch->nchan;
  for (int f = 0; f < m->nforce; f++) {
    const char *n = short_name(m->force[f].name);
    switch (m->force[f].type) {
      case FORCE_BUSH: /* on the arm (body b), bush axes */
        add(ch, n, "_fx", "N", 1.0), add(ch, n, "_fy", "N", 1.0), add(ch, n, "_fz", "N", 1.0);
        break;
      case FORCE_SPRING:
        add(ch, n, "_force", "N", 1.0), add(ch, n, "_length", "mm", 1e3);
        break;
      case FORCE_DAMPER:
        add(ch, n, "_force", "N", 1.0), add(ch, n, "_length", "mm", 1e3), add(ch, n, "_velocity", "mm/s", 1e3);
        break;
      case FORCE_BUMPSTOP:
        add(ch, n, "_force", "N", 1.0);
        break;
    }
  }
  wc->twist0 = ch->nchan;
  for (int b = 0; b < m->nbeam; b++) add(ch, short_name(m->beam[b].name), "_twist", "deg", RAD2DEG);
  wc->patch0 = -1;
  if (m->wheel[0].patch_point >= 0 && m->wheel[1].patch_point >= 0) {
    static const char *const names[6] = {"contact_patch_x_L", "contact_patch_y_L", "contact_patch_z_L",
                                         "contact_patch_x_R", "contact_patch_y_R", "contact_patch_z_R"};
    wc->patch0 = ch->nchan;
    for (int k = 0; k < 6; k++) channels_add(ch, names[k], "mm", 1e3);
  }
  if (ch->nchan > CHANNELS_MAX - 1) return -1;
  const double *l = m->point[m->wheel[0].centre].world0, *r = m->point[m->wheel[1].centre].world0;
  wc->track = l[1] - r[1];
  return 0;
}

/* Toe and camber (rad) of wheel w from its spin axis now. */
static void toe_camber(const Model *m, const SimData *d, int w, double *toe, double *camber) {
  const ModelWheel *wh = &m->wheel[w];
  double a[3];
  q_rotate(a, d->pose[m->point[wh->centre].body].q, wh->spin_axis);
  const double out = w == 0 ? a[1] : -a[1];
  *toe = atan2(a[0], out);
  *camber = atan2(-a[2], out);
}

static void fill_wheels(const Model *m, const SimData *d, const WheelChannels *wc, double *row) {
  double c[2][3];
  const double *c0[2];
  for (int w = 0; w < 2; w++) {
    sim_point(m, d, m->wheel[w].centre, c[w]);
    c0[w] = m->point[m->wheel[w].centre].world0;
  }
  row[WC_ZL] = c[0][2] - c0[0][2];
  row[WC_ZR] = c[1][2] - c0[1][2];
  row[WC_XL] = c[0][0] - c0[0][0];
  row[WC_XR] = c[1][0] - c0[1][0];
  row[WC_ROLL] = atan((row[WC_ZL] - row[WC_ZR]) / wc->track);
  for (int a = 0; a < m->nactuator; a++) row[WC_FL + a] = d->row_force[d->row0[sim_group_actuator(m, a)]];
  row[WC_TORQUE] = (row[WC_FL] - row[WC_FR]) * wc->track / 2.0;
  for (int w = 0; w < 2; w++) {
    const ModelWheel *wh = &m->wheel[w];
    if (wh->pivot >= 0) { /* the bush's force on the arm, along centre -> pivot: tension positive */
      double F[3], M[3], pivot[3], axis[3];
      sim_point(m, d, wh->pivot_point, pivot);
      sim_group_load_on_b(d, sim_group_force(m, wh->pivot), pivot, F, M);
      v3_sub(axis, pivot, c[w]);
      row[WC_TAL + w] = v3_dot(F, axis) / v3_norm(axis);
    }
    toe_camber(m, d, w, &row[WC_TOEL + w], &row[WC_CAMBERL + w]);
  }
  row[WC_TRACK] = (c[0][1] - c[1][1]) - wc->track;
}

static void fill_forces(const Model *m, const SimData *d, const WheelChannels *wc, double *row) {
  int k = wc->force0;
  for (int f = 0; f < m->nforce; f++) {
    const ForceOut *o = &d->fout[f];
    switch (m->force[f].type) {
      case FORCE_BUSH: {
        double F[3], M[3], local[3];
        const Bush *b = &m->force[f].bush;
        Pose frame;
        pose_mul(&frame, &d->pose[b->body_a], &b->frame_a);
        sim_group_load_on_b(d, sim_group_force(m, f), frame.p, F, M);
        q_rotate_inv(local, frame.q, F);
        for (int j = 0; j < 3; j++) row[k++] = local[j];
        break;
      }
      case FORCE_SPRING:
        row[k++] = o->spring.force;
        row[k++] = o->spring.length;
        break;
      case FORCE_DAMPER:
        row[k++] = o->damper.force;
        row[k++] = o->damper.length;
        row[k++] = o->damper.velocity;
        break;
      case FORCE_BUMPSTOP:
        row[k++] = o->bumpstop.force;
        break;
    }
  }
}

/* Each beam's end relative to its start, about the beam axis, from the design. */
static void fill_twists(const Model *m, const SimData *d, const WheelChannels *wc, double *row) {
  for (int b = 0; b < m->nbeam; b++) {
    const ModelBeam *beam = &m->beam[b];
    const int s = beam->first_body, e = beam->first_body + beam->elements;
    double qi[4], rel[4], rel0[4], rel0i[4], dq[4], rv[3];
    q_conj(qi, d->pose[s].q);
    q_mul(rel, qi, d->pose[e].q);
    q_conj(qi, m->body[s].pose0.q);
    q_mul(rel0, qi, m->body[e].pose0.q);
    q_conj(rel0i, rel0);
    q_mul(dq, rel, rel0i); /* the change of the end's rotation, in the start's axes */
    q_to_rotvec(rv, dq);
    row[wc->twist0 + b] = rv[0];
  }
}

/* The contact patches (points on the knuckles) from their design positions. */
static void fill_patches(const Model *m, const SimData *d, const WheelChannels *wc, double *row) {
  if (wc->patch0 < 0) return;
  for (int w = 0; w < 2; w++) {
    double p[3];
    const int id = m->wheel[w].patch_point;
    sim_point(m, d, id, p);
    for (int k = 0; k < 3; k++) row[wc->patch0 + 3 * w + k] = p[k] - m->point[id].world0[k];
  }
}

void wheel_channels_fill(const Model *m, const SimData *d, const WheelChannels *wc, double *row) {
  fill_wheels(m, d, wc, row + wc->first);
  fill_forces(m, d, wc, row);
  fill_twists(m, d, wc, row);
  fill_patches(m, d, wc, row);
}
