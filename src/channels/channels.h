/* channels.h: named, unit-tagged time series and the KPIs of a run.
 *
 * Values are stored in SI; each channel carries the unit it is written in and the factor
 * from SI to that unit, so CSV headers, JSON units and plot labels all come from this one
 * table and cannot drift apart. */
#ifndef CTBARIG_CHANNELS_H
#define CTBARIG_CHANNELS_H

#include <stddef.h>

#define CHANNELS_MAX 128
#define KPI_MAX 64 /* modes: up to 50 frequencies */

typedef struct {
  char name[48];
  char unit[16];  /* unit written to files: "mm", "N", "deg", "s", "-" */
  double scale;   /* file value = SI value * scale */
} ChannelDef;

typedef struct {
  int nchan;
  ChannelDef def[CHANNELS_MAX];
  size_t rows, cap;
  double *data;   /* rows x nchan, SI */
} Channels;

typedef struct {
  char name[48];  /* carries its unit, e.g. tip_displacement_mm */
  char unit[16];
  double value;   /* in `unit` */
} Kpi;

typedef struct {
  int n;
  Kpi kpi[KPI_MAX];
} KpiSet;

void channels_init(Channels *c);
void channels_free(Channels *c);
/* Adds a channel; returns its column index. */
int channels_add(Channels *c, const char *name, const char *unit, double scale);
/* Appends a row (all channels zero) and returns it for filling, SI. NULL if out of memory. */
double *channels_append(Channels *c);
/* Column index of a channel, or -1. */
int channels_find(const Channels *c, const char *name);

void kpi_set(KpiSet *k, const char *name, const char *unit, double value);
const Kpi *kpi_find(const KpiSet *k, const char *name);

#endif
