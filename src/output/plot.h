/* plot.h: engineering line plots (PNG or SVG) drawn with PLplot. Plain data in: no
 * dependency on the model, the scenario or the channels.
 *
 * A plot is one main panel (series over an optional light tolerance band) and an optional
 * second panel below it that shares the x axis (e.g. the error of a curve against its
 * reference, with optional +-limit lines). White background, black axes and text, light grey
 * major grid, the Okabe-Ito colour-blind-safe palette for the series (in order: blue,
 * vermillion, bluish green, reddish purple, orange, sky blue, black), 2 px lines at
 * 1280 x 720 (text and lines scale with the image height), each panel's legend box outside
 * it on its right (it covers no data), horizontal y tick labels, the title and a smaller
 * subtitle above the main panel. Axis ranges cover every series and the band with a small
 * margin; constant data get a non-zero range around the value. The lower panel's values are
 * shown in units of 10^e when they are below 0.01 or from 1e5 up, the factor written into its
 * axis label ("error [10^-4 deg]", a superscript), never PLplot's own "(x10^n)" beside it.
 *
 * Deterministic: the same spec gives the same bytes (no timestamps in either format).
 * PLplot keeps global state and is not thread-safe: call plot_write from one thread at a
 * time. Each call works in a stream of its own (plmkstrm ... plend1) and restores the
 * caller's current PLplot stream, so it may be called any number of times in one process. */
#ifndef CTBARIG_PLOT_H
#define CTBARIG_PLOT_H

#include <stddef.h>

typedef struct {
  const char *label;       /* legend text (include the unit if it differs from the axis);
                            * NULL or "": no legend entry */
  const double *x, *y;     /* n points, already in the units of the axes */
  int n;                   /* >= 2 */
  int dashed;              /* 0 solid line, 1 dashed (e.g. a reference curve) */
  int markers;             /* 1: also draw a small marker at every point */
} PlotSeries;

typedef struct {
  const char *title;       /* e.g. the rig name; may be NULL */
  const char *subtitle;    /* e.g. "roll_stiffness_Nm_per_deg = 983.9 N m/deg"; may be NULL */
  const char *xlabel, *ylabel;   /* with units: "roll angle [deg]"; may be NULL */
  int width, height;       /* pixels for png; the same nominal size for svg (its width and
                            * height attributes are in pt, the viewBox is 0 0 width height) */
  int nseries;             /* >= 1 */
  const PlotSeries *series;
  /* optional tolerance band drawn as a light filled area behind the curves (NULL: none);
   * nband >= 2 points, band_lo[i] <= band_hi[i] */
  const double *band_x, *band_lo, *band_hi;
  int nband;
  const char *band_label;  /* legend text of the band; NULL or "": no legend entry */
  /* optional second panel below the main one (NULL: none): e.g. the error curve */
  const PlotSeries *lower;       /* one series */
  const char *lower_ylabel;
  const double *lower_limit;     /* optional: one value L > 0, dashed lines at +L and -L in
                                  * the lower panel (NULL: none) */
} PlotSpec;

/* Smallest and largest accepted width and height, in pixels. */
#define PLOT_MIN_SIZE 200
#define PLOT_MAX_SIZE 8192

/* Writes path; the device from the extension (case-insensitive): .png (drawn by PLplot's
 * extcairo into memory, written with libpng at zlib level 2) or .svg (PLplot's svg). 0, or -1
 * with a message in err (bad size, no points, non-finite data, unknown extension, device not
 * installed, PLplot failure), or PLOT_WRITE_FAILED when the file could not be written whole
 * (a PNG: every write checked; an SVG: checked after PLplot closed it, it must end with
 * </svg>). A spec that fails validation leaves path untouched; a failure after the file was
 * opened removes it. */
#define PLOT_WRITE_FAILED (-2)
int plot_write(const char *path, const PlotSpec *spec, char *err, size_t errlen);

/* Starts loading what the first plot of the process needs (PLplot's cairo driver, Pango,
 * fontconfig, a page of width x height) on a thread of its own, to be done while the caller
 * does something else; the first plot waits for it. Once per process; call it from the thread
 * that plots, before it plots. */
void plot_prepare(int width, int height);

/* A batch of plots whose PNGs are compressed and written on a thread of their own while the
 * caller draws the next plot (the same bytes). NULL when the thread cannot be started: the
 * functions below then write at once, like plot_write. */
typedef struct PlotBatch PlotBatch;
PlotBatch *plot_batch_create(void);

/* plot_write, the PNG queued on the batch: PLOT_WRITE_FAILED is also the answer when an
 * earlier PNG of the batch could not be written (err names it). */
int plot_batch_write(PlotBatch *b, const char *path, const PlotSpec *spec, char *err, size_t errlen);

/* Waits for the batch's PNGs and frees it: 0, or PLOT_WRITE_FAILED with the first file that
 * could not be written. Call it before using the files, also after an error. NULL: 0. */
int plot_batch_finish(PlotBatch *b, char *err, size_t errlen);

#endif
