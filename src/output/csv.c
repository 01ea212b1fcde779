/* csv.c: channels.csv. Numbers are printed with %.10g, so the same run gives the same bytes. */
#include <errno.h>
#include <string.h>

#include "output/output.h"

int output_csv(const char *path, const Channels *ch, char *err, size_t errlen) {
  FILE *f = fopen(path, "w");
  if (!f) {
    snprintf(err, errlen, "%s: cannot write: %s", path, strerror(errno));
    return -1;
  }
  for (int c = 0; c < ch->nchan; c++)
    fprintf(f, "%s%s [%s]", c ? "," : "", ch->def[c].name, ch->def[c].unit);
  fputc('\n', f);
  for (size_t r = 0; r < ch->rows; r++) {
    const double *row = ch->data + r * (size_t)ch->nchan;
    for (int c = 0; c < ch->nchan; c++) {
      const double v = row[c] * ch->def[c].scale;
      fprintf(f, "%s%.10g", c ? "," : "", v == 0.0 ? 0.0 : v); /* no "-0" */
    }
    fputc('\n', f);
  }
  return output_fclose(f, path, err, errlen);
}
