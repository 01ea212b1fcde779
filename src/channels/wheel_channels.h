/* wheel_channels.h: what a K&C rig measures at the wheels, for any model with two wheels
 * (a template's wheel centres, spin axes and pivot bushes) and its force elements.
 *
 * Channels (appended from column `first` on): wheel-centre z and x (left, right), roll
 * angle, actuator forces, roll torque, trailing-arm axial forces, toe, camber, track change;
 * then per force element its force(s), length and velocity; then every beam's twist; then,
 * for wheels with a contact patch (a tyre), the patch's x, y, z displacement from the design.
 * Conventions (src/README.md, ISO 8855): roll angle phi = atan((zL - zR) / T), positive with the
 * left wheel up, T the design track; roll torque M = (FL - FR) T / 2 from the upward actuator
 * forces on the wheels; trailing-arm axial force positive in tension (the pivot bush pulls
 * the arm towards the pivot); toe positive toe-in, camber positive top outward. */
#ifndef CTBARIG_CHANNELS_WHEEL_CHANNELS_H
#define CTBARIG_CHANNELS_WHEEL_CHANNELS_H

#include "channels/channels.h"
#include "model/model.h"
#include "sim/sim.h"

/* Offsets from WheelChannels.first. */
enum { WC_ZL, WC_ZR, WC_ROLL, WC_FL, WC_FR, WC_TORQUE, WC_TAL, WC_TAR, WC_TOEL, WC_TOER, WC_CAMBERL,
       WC_CAMBERR, WC_TRACK, WC_XL, WC_XR, WC_FIXED };

typedef struct {
  int first;           /* column of WC_ZL */
  int force0;          /* first force-element column */
  int twist0;          /* first beam-twist column */
  int patch0;          /* first contact-patch column (x, y, z left, then right), or -1 */
  double track;        /* m, design */
} WheelChannels;

/* Appends the channels; -1 if the table is full. */
int wheel_channels_add(const Model *m, Channels *ch, WheelChannels *wc);

/* Fills the wheel channels of `row` (SI) from the state after the last step. */
void wheel_channels_fill(const Model *m, const SimData *d, const WheelChannels *wc, double *row);

#endif
