/* html.h (report): an HTML page built as a libxml2 tree and written by libxml2's HTML
 * serialiser, so that every string that reaches the page (rig names, file names, messages,
 * --set texts) is escaped by the library, never by hand. Text that is not valid UTF-8 is
 * made valid (GLib) before it enters the tree.
 *
 * A page is: <!DOCTYPE html>, a head with its charset, title and the one style sheet, and a
 * body with a header (title, status badge, one line saying what the status means) and the
 * sections the reports add. The bytes are a function of what was added: no date, no host. */
#ifndef CTBARIG_REPORT_HTML_H
#define CTBARIG_REPORT_HTML_H

#include <stddef.h>

#include <libxml/HTMLtree.h>

typedef struct {
  htmlDocPtr doc;
  xmlNodePtr body;
  xmlNodePtr main;  /* where the sections go */
  int nembed;       /* embedded SVGs so far: each gets its own id prefix */
  int nfigure;      /* figure numbers for captions */
  int ntable;       /* table numbers for captions */
} ReportPage;

/* A page titled `title`, its header showing `kind` ("run report"), the status badge `status`
 * (its CSS class is the status itself) and the sentence `verdict`. 0, or -1 (out of memory). */
int report_page_new(ReportPage *p, const char *title, const char *kind, const char *status, const char *verdict);
/* Serialises the page and writes it to `path` with checked writes (output_fclose). 0, or -1
 * with err "PATH: write failed: ...". */
int report_page_write(ReportPage *p, const char *path, char *err, size_t errlen);
void report_page_free(ReportPage *p);

/* A new child element `tag` of parent, with class `cls` (NULL: none). */
xmlNodePtr report_el(xmlNodePtr parent, const char *tag, const char *cls);
/* The same with a text child (escaped when written). */
xmlNodePtr report_el_text(xmlNodePtr parent, const char *tag, const char *cls, const char *text);
/* Appends text (made valid UTF-8) to n. */
void report_text(xmlNodePtr n, const char *text);
void report_textf(xmlNodePtr n, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Sets an attribute (the value made valid UTF-8; escaped when written). */
void report_attr(xmlNodePtr n, const char *name, const char *value);

/* A section <section id=ID><h2>TITLE</h2>...: returns the section. */
xmlNodePtr report_section(ReportPage *p, const char *id, const char *title);
/* A numbered table with caption "Table N: CAPTION" and the header cells `head` (ncol of
 * them; a cell "name [unit]" is shown as name with its unit below); returns its <tbody>. */
xmlNodePtr report_table(ReportPage *p, xmlNodePtr parent, const char *cls, const char *caption, int ncol,
                        const char *const *head);
/* A new row of tbody; report_cell adds a text cell, report_cell_num a number cell (right-
 * aligned, tabular figures). */
xmlNodePtr report_row(xmlNodePtr tbody);
xmlNodePtr report_cell(xmlNodePtr row, const char *text);
xmlNodePtr report_cell_num(xmlNodePtr row, const char *text);
/* A <figure> with the caption "Figure N: CAPTION" (the content goes before the caption:
 * returns the figure; call report_figure_caption when its content is in). */
xmlNodePtr report_figure(ReportPage *p, xmlNodePtr parent);
void report_figure_caption(ReportPage *p, xmlNodePtr figure, const char *caption);
/* A definition list of label/value pairs: returns the <dl>; report_pair adds one. */
xmlNodePtr report_pairs(xmlNodePtr parent);
void report_pair(xmlNodePtr dl, const char *label, const char *value);

/* The contents list under the header: report_nav_section adds a section and its link. */
typedef struct {
  xmlNodePtr list;
} ReportNav;
void report_nav_init(ReportPage *p, ReportNav *nav);
xmlNodePtr report_nav_section(ReportPage *p, ReportNav *nav, const char *id, const char *title);
/* The closing line: "Written by ctbarig from FROM." */
void report_footer(ReportPage *p, const char *from);

/* printf into buf; returns buf. */
const char *report_textf_buf(char *buf, size_t size, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* A number as the report shows it: %.6g, "-" for NaN/infinite (never "nan"), "−" (U+2212)
 * for the minus sign. buf of at least 32 bytes; returns buf. */
const char *report_num(double v, char *buf, size_t size);

#endif
