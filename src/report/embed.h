/* embed.h (report): files of a run put into its page, so that the page needs nothing else:
 * an SVG plot inline (parsed with libxml2, every id given the page-unique prefix so that two
 * plots' clip paths do not collide; scripts, style sheets, event attributes and links out of the
 * document dropped), a PNG as a data: URI (base64 by GLib) with its pixel size from its header
 * (libpng). */
#ifndef CTBARIG_REPORT_EMBED_H
#define CTBARIG_REPORT_EMBED_H

#include <stddef.h>

#include "report/html.h"

/* Appends the <svg> of the file `path` to parent, labelled `label` (aria-label). 0, or -1 with
 * err "PATH: ..." (not a readable SVG). */
int report_svg(ReportPage *p, xmlNodePtr parent, const char *path, const char *label, char *err, size_t errlen);

/* Appends <img src="data:image/png;base64,..." alt=ALT width height> for the PNG `path`. 0,
 * or -1 with err "PATH: ..." (not a readable PNG). */
int report_png(xmlNodePtr parent, const char *path, const char *alt, char *err, size_t errlen);

/* Base64 (RFC 4648, with padding) of len bytes: a new string (g_free), or NULL. */
char *report_base64(const unsigned char *data, size_t len);

#endif
