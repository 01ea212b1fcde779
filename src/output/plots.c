/* plots.c: the plots of a run (the rig's `outputs: plots:` or its test type's defaults) as
 * PNG and SVG in DIR/plots/, each titled with the rig name and, as its subtitle, its own KPI:
 * the one the plot shows (own_kpi below; e.g. the toe plot: roll steer), none if the run has
 * no KPI of that quantity. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "output/output.h"
#include "output/plot.h"

/* "roll_angle [deg]" from the channel table. */
static void label(const Channels *ch, int c, char *out, size_t len) {
  char name[64];
  snprintf(name, sizeof name, "%s", ch->def[c].name);
  for (char *p = name; *p; p++)
    if (*p == '_') *p = ' ';
  snprintf(out, len, "%s [%s]", name, ch->def[c].unit);
}

/* The quantity a plot's KPI names: the plot's name, or the word of its KPI where the two differ
 * (roll torque over roll angle is the roll stiffness; toe is steer). */
static const char *kpi_word(const char *plot) {
  static const char *const words[][2] = {
      {"roll_torque", "roll_stiffness"}, {"toe", "steer"}, {"wheel_load", "wheel_rate"}, {"frequencies", "frequency"}};
  for (size_t i = 0; i < sizeof words / sizeof words[0]; i++)
    if (!strcmp(plot, words[i][0])) return words[i][1];
  return plot;
}

/* The plot's own KPI: the first (in the run's order, the test's own KPIs before the K&C
 * suite's) whose name has the plot's quantity in it, or NULL. */
static const Kpi *own_kpi(const ModelPlot *p, const KpiSet *kpi) {
  const char *word = kpi_word(p->name);
  for (int i = 0; kpi && i < kpi->n; i++)
    if (strstr(kpi->kpi[i].name, word)) return &kpi->kpi[i];
  return NULL;
}

static int one_plot(PlotBatch *batch, const char *dir, const Model *m, const ModelPlot *p, const Channels *ch,
                    const KpiSet *kpi, char *err, size_t errlen) {
  const int cx = channels_find(ch, p->x);
  if (cx < 0) {
    snprintf(err, errlen, "plot '%s': no channel '%s' in this run", p->name, p->x);
    return -1;
  }
  const size_t n = ch->rows;
  double *buf = malloc((size_t)(p->ny + 1) * n * sizeof *buf);
  if (!buf) {
    snprintf(err, errlen, "plot '%s': out of memory", p->name);
    return -1;
  }
  PlotSeries series[MODEL_MAX_PLOT_Y];
  char labels[MODEL_MAX_PLOT_Y][96], ylabel[640] = "", xlabel[96], subtitle[160] = "";
  for (size_t r = 0; r < n; r++) buf[r] = ch->data[r * (size_t)ch->nchan + (size_t)cx] * ch->def[cx].scale;
  int rc = 0;
  for (int k = 0; k < p->ny && rc == 0; k++) {
    const int cy = channels_find(ch, p->y[k]);
    if (cy < 0) {
      snprintf(err, errlen, "plot '%s': no channel '%s' in this run", p->name, p->y[k]);
      rc = -1;
      break;
    }
    double *y = buf + (size_t)(k + 1) * n;
    for (size_t r = 0; r < n; r++) y[r] = ch->data[r * (size_t)ch->nchan + (size_t)cy] * ch->def[cy].scale;
    label(ch, cy, labels[k], sizeof labels[k]);
    series[k] = (PlotSeries){labels[k], buf, y, (int)n, 0, n <= 200};
    if (k == 0) snprintf(ylabel, sizeof ylabel, "%s", labels[k]);
  }
  if (rc == 0 && p->ny > 1) /* several curves: the plot's name and the first one's unit */
    snprintf(ylabel, sizeof ylabel, "%s [%s]", p->name, ch->def[channels_find(ch, p->y[0])].unit);
  label(ch, cx, xlabel, sizeof xlabel);
  const Kpi *own = own_kpi(p, kpi);
  if (own) snprintf(subtitle, sizeof subtitle, "%s = %.6g %s", own->name, own->value, own->unit);
  const PlotSpec spec = {.title = m->rig, .subtitle = own ? subtitle : NULL, .xlabel = xlabel, .ylabel = ylabel,
                         .width = m->plot_width, .height = m->plot_height, .nseries = p->ny, .series = series};
  char path[8192];
  for (int fmt = 0; rc == 0 && fmt < 2; fmt++) {
    snprintf(path, sizeof path, "%s/%s.%s", dir, p->name, fmt ? "svg" : "png");
    rc = plot_batch_write(batch, path, &spec, err, errlen);
  }
  free(buf);
  return rc;
}

int output_plots(const char *run_dir, const Model *m, const Channels *ch, const KpiSet *kpi, char *err, size_t errlen) {
  if (m->nplot == 0) return 0;
  if (ch->rows < 2) {
    snprintf(err, errlen, "plots: the run recorded %zu rows, a plot needs two", ch->rows);
    return -1;
  }
  char dir[4096];
  snprintf(dir, sizeof dir, "%s/plots", run_dir);
  if (mkdir(dir, 0777) && errno != EEXIST) {
    snprintf(err, errlen, "%s: cannot create: %s", dir, strerror(errno));
    return PLOT_WRITE_FAILED;
  }
  PlotBatch *batch = plot_batch_create(); /* drawn on two processes at once */
  int rc = 0;
  for (int i = 0; i < m->nplot && rc == 0; i++) rc = one_plot(batch, dir, m, &m->plot[i], ch, kpi, err, errlen);
  char werr[1024];
  const int written = plot_batch_finish(batch, werr, sizeof werr);
  if (rc == 0 && written) snprintf(err, errlen, "%s", werr);
  return rc ? rc : written;
}
