/* channels.c: the channel table and KPI set. */
#include "channels/channels.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void channels_init(Channels *c) { memset(c, 0, sizeof *c); }

void channels_free(Channels *c) {
  free(c->data);
  memset(c, 0, sizeof *c);
}

int channels_add(Channels *c, const char *name, const char *unit, double scale) {
  if (c->nchan >= CHANNELS_MAX || c->rows > 0) return -1;
  ChannelDef *d = &c->def[c->nchan];
  snprintf(d->name, sizeof d->name, "%s", name);
  snprintf(d->unit, sizeof d->unit, "%s", unit);
  d->scale = scale;
  return c->nchan++;
}

double *channels_append(Channels *c) {
  if (c->rows == c->cap) {
    size_t cap = c->cap ? 2 * c->cap : 1024;
    double *data = realloc(c->data, cap * (size_t)c->nchan * sizeof *data);
    if (!data) return NULL;
    c->data = data;
    c->cap = cap;
  }
  double *row = c->data + c->rows * (size_t)c->nchan;
  memset(row, 0, (size_t)c->nchan * sizeof *row);
  c->rows++;
  return row;
}

int channels_find(const Channels *c, const char *name) {
  for (int i = 0; i < c->nchan; i++)
    if (strcmp(c->def[i].name, name) == 0) return i;
  return -1;
}

void kpi_set(KpiSet *k, const char *name, const char *unit, double value) {
  Kpi *slot = (Kpi *)kpi_find(k, name);
  if (!slot) {
    if (k->n >= KPI_MAX) return;
    slot = &k->kpi[k->n++];
    snprintf(slot->name, sizeof slot->name, "%s", name);
  }
  snprintf(slot->unit, sizeof slot->unit, "%s", unit);
  slot->value = value;
}

const Kpi *kpi_find(const KpiSet *k, const char *name) {
  for (int i = 0; i < k->n; i++)
    if (strcmp(k->kpi[i].name, name) == 0) return &k->kpi[i];
  return NULL;
}
