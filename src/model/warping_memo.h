/* warping_memo.h (model): a thin-walled beam's warping solve remembered for the exact bytes it
 * read (see warping_memo.c). Internal to the model compiler. */
#ifndef CTBARIG_WARPING_MEMO_H
#define CTBARIG_WARPING_MEMO_H

#include "model/model.h"

/* 1 and the elements (first b->elements of el) and b's torsion figures set as the solve would
 * set them, when the same beam, restrained flags (b->elements + 1 bytes) and elements were
 * solved before in this process; 0 otherwise (nothing changed). */
int warping_memo_get(ModelBeam *b, BeamElement *el, const unsigned char *restrained);

/* Remembers a solve: `before` the elements as they were before it, `after` as it left them,
 * b with its torsion figures set. Out of memory: not remembered. */
void warping_memo_put(const ModelBeam *b, const BeamElement *before, const BeamElement *after,
                      const unsigned char *restrained);

/* Switches the memo on (the default) or off for this process (the tests compare the two). */
void warping_memo_enable(int on);

/* How many solves this process took from the memo (tests). */
unsigned long warping_memo_hits(void);

#endif
