/* warping_memo.c (model): the restrained torsion of a thin-walled beam remembered within a
 * process.
 *
 * torsion_beam.c's warping solve (the 1 mm grid under an end torque, axial forces and bending
 * moments) is most of a torsion beam's compile (about 4 of a CTBA's 5 ms). A design study
 * compiles the same axle once per test (opposite travel, parallel travel, lateral load: the
 * same model block, other test blocks), so it solves the same beam several times. The solve is
 * a function of what it reads: the beam as compiled (its regions' profiles, length, element
 * split, material, switches), which of its nodes are restrained, and its elements as expand()
 * made them. Those bytes are the key; the value is the elements after the solve and the beam's
 * two torsion figures. A hit compares the whole key (memcmp), so a hit gives exactly the bytes
 * the solve would; anything that differs, even in padding, is a miss and the beam is solved.
 * A few entries (a study's worker holds one design at a time), least recently used replaced.
 * Per process (a study's workers are processes): no locking. */
#include "model/warping_memo.h"

#include <stdlib.h>
#include <string.h>

#define MEMO_ENTRIES 4

typedef struct {
  unsigned char *key;
  size_t key_len;
  BeamElement *elem; /* after the solve */
  int n;
  double torsion_Nm_rad, torsion_free_Nm_rad;
  unsigned long used;
} MemoEntry;

static MemoEntry memo[MEMO_ENTRIES];
static unsigned long memo_clock, memo_hits;
static int memo_off; /* tests: warping_memo_enable(0) */

static int memo_enabled(void) { return !memo_off; }

void warping_memo_enable(int on) { memo_off = !on; }

unsigned long warping_memo_hits(void) { return memo_hits; }

/* The key: the beam with its pointer and its outputs cleared, its regions, the restrained
 * flags and the elements before the solve. */
static unsigned char *make_key(const ModelBeam *b, const BeamElement *el, const unsigned char *restrained,
                               size_t *len) {
  const size_t nb = sizeof *b, nr = (size_t)b->nregion * sizeof *b->region, nf = (size_t)b->elements + 1;
  const size_t ne = (size_t)b->elements * sizeof *el;
  *len = nb + nr + nf + ne;
  unsigned char *k = malloc(*len);
  if (!k) return NULL;
  ModelBeam copy;
  memcpy(&copy, b, nb);
  copy.region = NULL;
  copy.torsion_Nm_rad = copy.torsion_free_Nm_rad = 0.0;
  memcpy(k, &copy, nb);
  if (nr) memcpy(k + nb, b->region, nr);
  memcpy(k + nb + nr, restrained, nf);
  memcpy(k + nb + nr + nf, el, ne);
  return k;
}

int warping_memo_get(ModelBeam *b, BeamElement *el, const unsigned char *restrained) {
  if (!memo_enabled()) return 0;
  size_t len;
  unsigned char *key = make_key(b, el, restrained, &len);
  if (!key) return 0;
  int hit = 0;
  for (int i = 0; i < MEMO_ENTRIES && !hit; i++) {
    MemoEntry *e = &memo[i];
    if (!e->key || e->key_len != len || e->n != b->elements || memcmp(e->key, key, len) != 0) continue;
    memcpy(el, e->elem, (size_t)e->n * sizeof *el);
    b->torsion_Nm_rad = e->torsion_Nm_rad;
    b->torsion_free_Nm_rad = e->torsion_free_Nm_rad;
    e->used = ++memo_clock;
    memo_hits++;
    hit = 1;
  }
  free(key);
  return hit;
}

void warping_memo_put(const ModelBeam *b, const BeamElement *before, const BeamElement *after,
                      const unsigned char *restrained) {
  if (!memo_enabled()) return;
  size_t len;
  unsigned char *key = make_key(b, before, restrained, &len);
  BeamElement *copy = malloc((size_t)b->elements * sizeof *copy + 1);
  if (!key || !copy) {
    free(key), free(copy);
    return; /* not remembered: the next compile solves again */
  }
  memcpy(copy, after, (size_t)b->elements * sizeof *copy);
  MemoEntry *slot = &memo[0];
  for (int i = 1; i < MEMO_ENTRIES; i++)
    if (!memo[i].key || (slot->key && memo[i].used < slot->used)) slot = &memo[i];
  free(slot->key), free(slot->elem);
  *slot = (MemoEntry){.key = key, .key_len = len, .elem = copy, .n = b->elements,
                      .torsion_Nm_rad = b->torsion_Nm_rad, .torsion_free_Nm_rad = b->torsion_free_Nm_rad,
                      .used = ++memo_clock};
}
