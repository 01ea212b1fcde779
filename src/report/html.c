/* html.c (report): the page as a libxml2 HTML tree (see html.h): elements, escaped text,
 * numbered tables and figures, the style sheet, and the checked write of the serialised page. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <glib.h>
#include <libxml/HTMLtree.h>
#include <libxml/tree.h>

#include "output/output.h"
#include "report/html.h"

/* One style sheet for every report: readable on screen at 1280 px and printed on A4. */
static const char STYLE[] =
    ":root{--ink:#1d2430;--muted:#5b6675;--line:#d5dbe3;--head:#dfe7f0;--band:#16324f;--zebra:#f5f7fa}\n"
    "*{box-sizing:border-box}\n"
    "body{margin:0;background:#fff;color:var(--ink);font:15px/1.5 'DejaVu Sans','Liberation Sans',Arial,sans-serif}\n"
    "header.top{background:var(--band);color:#fff;padding:18px max(32px,calc((100% - 1116px) / 2)) 16px}\n"
    "header.top .kind{font-size:12px;letter-spacing:.08em;text-transform:uppercase;opacity:.8}\n"
    "header.top h1{margin:2px 0 8px;font-size:26px;font-weight:600;word-break:break-all}\n"
    ".badge{display:inline-block;padding:2px 12px;border-radius:12px;font-weight:700;font-size:14px;"
    "margin-right:10px;color:#fff;background:#6b7785}\n"
    ".badge.ok,.badge.pass,.badge.complete{background:#1e7d3a}\n"
    ".badge.fail,.badge.failed{background:#b3261e}\n"
    ".badge.not_settled,.badge.complete_with_failures{background:#b86e00}\n"
    ".badge.interrupted,.badge.incomplete{background:#6b7785}\n"
    ".verdict{font-size:15px}\n"
    "main{max-width:1180px;margin:0 auto;padding:8px 32px 40px}\n"
    "nav.toc{font-size:13px;color:var(--muted);margin:12px 0 0}\n"
    "nav.toc a{color:inherit;margin-right:14px}\n"
    "section{margin-top:26px}\n"
    "h2{font-size:19px;font-weight:600;border-bottom:2px solid var(--line);padding-bottom:4px;margin:0 0 12px}\n"
    "h3{font-size:16px;font-weight:600;margin:18px 0 8px}\n"
    "p{margin:6px 0}\n"
    ".muted{color:var(--muted)}\n"
    "code,.mono{font-family:'DejaVu Sans Mono','Liberation Mono',monospace;font-size:13px;word-break:break-all}\n"
    "dl.pairs{display:grid;grid-template-columns:max-content 1fr;gap:3px 18px;margin:6px 0}\n"
    "dl.pairs dt{color:var(--muted)}\n"
    "dl.pairs dd{margin:0;word-break:break-word}\n"
    "table{border-collapse:collapse;margin:6px 0 4px;font-size:14px;min-width:50%}\n"
    "caption{caption-side:top;text-align:left;font-size:13px;color:var(--muted);padding:0 0 4px}\n"
    "th,td{border-bottom:1px solid var(--line);padding:4px 12px;text-align:left;vertical-align:top}\n"
    "thead th{background:var(--head);font-weight:600;border-bottom:2px solid #b9c4d2}\n"
    "th .unit{display:block;font-weight:400;color:var(--muted);font-size:12px}\n"
    "tbody tr:nth-child(even){background:var(--zebra)}\n"
    "td.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}\n"
    "td.pass{color:#1e7d3a;font-weight:600}\n"
    "td.fail{color:#b3261e;font-weight:700}\n"
    ".wide{overflow-x:auto}\n"
    "td code,th code{word-break:normal;overflow-wrap:anywhere}\n"
    "figure{margin:14px 0 22px;border:1px solid var(--line);border-radius:4px;padding:10px;break-inside:avoid}\n"
    "figure svg,figure img{display:block;width:100%;max-width:880px;height:auto;margin:0 auto}\n"
    "figcaption{font-size:13px;color:var(--muted);margin-top:6px}\n"
    ".grid2{display:grid;grid-template-columns:1fr 1fr;gap:0 18px}\n"
    "ul.warnings li{color:#8a4b00}\n"
    "details summary{cursor:pointer;color:var(--muted);font-size:14px}\n"
    "footer{max-width:1116px;margin:10px auto 30px;font-size:12px;color:var(--muted);border-top:1px solid var(--line);padding-top:8px}\n"
    "@page{size:A4;margin:14mm}\n"
    "@media print{body{font-size:11pt}header.top{-webkit-print-color-adjust:exact;print-color-adjust:exact}"
    "main{max-width:none;padding:0 4mm}.grid2{grid-template-columns:1fr}nav.toc{display:none}"
    ".wide{overflow:visible}table{font-size:8pt}th,td{padding:2px 5px}td code{font-size:7.5pt}"
    "h2,h3,caption,thead{break-after:avoid}tr{break-inside:avoid}"
    "thead th,.badge{-webkit-print-color-adjust:exact;print-color-adjust:exact}}\n";

/* text as valid UTF-8 (invalid bytes become U+FFFD), g_free'd by the caller. */
static char *valid(const char *text) { return g_utf8_make_valid(text ? text : "", -1); }

xmlNodePtr report_el(xmlNodePtr parent, const char *tag, const char *cls) {
  xmlNodePtr n = xmlNewChild(parent, NULL, BAD_CAST tag, NULL);
  if (n && cls) xmlNewProp(n, BAD_CAST "class", BAD_CAST cls);
  return n;
}

void report_text(xmlNodePtr n, const char *text) {
  if (!n) return;
  char *v = valid(text);
  xmlNodeAddContent(n, BAD_CAST v); /* a text node: escaped by the serialiser */
  g_free(v);
}

void report_textf(xmlNodePtr n, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  char *s = g_strdup_vprintf(fmt, ap);
  va_end(ap);
  report_text(n, s);
  g_free(s);
}

xmlNodePtr report_el_text(xmlNodePtr parent, const char *tag, const char *cls, const char *text) {
  xmlNodePtr n = report_el(parent, tag, cls);
  report_text(n, text);
  return n;
}

void report_attr(xmlNodePtr n, const char *name, const char *value) {
  if (!n) return;
  char *v = valid(value);
  xmlSetProp(n, BAD_CAST name, BAD_CAST v);
  g_free(v);
}

const char *report_num(double v, char *buf, size_t size) {
  if (!isfinite(v)) {
    snprintf(buf, size, "-");
    return buf;
  }
  char tmp[40];
  snprintf(tmp, sizeof tmp, "%.6g", v == 0 ? 0.0 : v); /* no "-0" */
  if (tmp[0] == '-') snprintf(buf, size, "\xe2\x88\x92%s", tmp + 1); /* U+2212 MINUS SIGN */
  else snprintf(buf, size, "%s", tmp);
  return buf;
}

xmlNodePtr report_section(ReportPage *p, const char *id, const char *title) {
  xmlNodePtr s = report_el(p->main, "section", NULL);
  report_attr(s, "id", id);
  report_el_text(s, "h2", NULL, title);
  return s;
}

/* "name [unit]" -> name and unit (unit "" when there is none). */
static void split_unit(const char *head, char *name, size_t nsize, char *unit, size_t usize) {
  const char *open = strrchr(head, '[');
  const size_t len = strlen(head);
  if (open && open > head && len > 0 && head[len - 1] == ']') {
    size_t n = (size_t)(open - head);
    while (n > 0 && head[n - 1] == ' ') n--;
    snprintf(name, nsize, "%.*s", (int)n, head);
    snprintf(unit, usize, "%.*s", (int)(len - 1 - (size_t)(open - head) - 1), open + 1);
  } else {
    snprintf(name, nsize, "%s", head);
    unit[0] = '\0';
  }
}

xmlNodePtr report_table(ReportPage *p, xmlNodePtr parent, const char *cls, const char *caption, int ncol,
                        const char *const *head) {
  xmlNodePtr wrap = report_el(parent, "div", "wide");
  xmlNodePtr t = report_el(wrap, "table", cls);
  p->ntable++;
  report_textf(report_el(t, "caption", NULL), "Table %d: %s", p->ntable, caption);
  xmlNodePtr tr = report_el(report_el(t, "thead", NULL), "tr", NULL);
  for (int i = 0; i < ncol; i++) {
    char name[256], unit[64];
    split_unit(head[i], name, sizeof name, unit, sizeof unit);
    xmlNodePtr th = report_el_text(tr, "th", NULL, name);
    if (unit[0]) report_el_text(th, "span", "unit", unit);
  }
  return report_el(t, "tbody", NULL);
}

xmlNodePtr report_row(xmlNodePtr tbody) { return report_el(tbody, "tr", NULL); }
xmlNodePtr report_cell(xmlNodePtr row, const char *text) { return report_el_text(row, "td", NULL, text); }
xmlNodePtr report_cell_num(xmlNodePtr row, const char *text) { return report_el_text(row, "td", "num", text); }

xmlNodePtr report_figure(ReportPage *p, xmlNodePtr parent) {
  p->nfigure++;
  return report_el(parent, "figure", NULL);
}

void report_figure_caption(ReportPage *p, xmlNodePtr figure, const char *caption) {
  report_textf(report_el(figure, "figcaption", NULL), "Figure %d: %s", p->nfigure, caption);
}

xmlNodePtr report_pairs(xmlNodePtr parent) { return report_el(parent, "dl", "pairs"); }

void report_pair(xmlNodePtr dl, const char *label, const char *value) {
  report_el_text(dl, "dt", NULL, label);
  report_el_text(dl, "dd", NULL, value);
}

void report_nav_init(ReportPage *p, ReportNav *nav) {
  nav->list = report_el(p->main, "nav", "toc");
  report_text(nav->list, "Contents: ");
}

xmlNodePtr report_nav_section(ReportPage *p, ReportNav *nav, const char *id, const char *title) {
  char href[80];
  snprintf(href, sizeof href, "#%s", id);
  report_attr(report_el_text(nav->list, "a", NULL, title), "href", href);
  return report_section(p, id, title);
}

void report_footer(ReportPage *p, const char *from) {
  xmlNodePtr f = report_el(p->body, "footer", NULL);
  report_textf(f, "Written by ctbarig from %s. Every number on this page is in those files.", from);
}

const char *report_textf_buf(char *buf, size_t size, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, size, fmt, ap);
  va_end(ap);
  return buf;
}

int report_page_new(ReportPage *p, const char *title, const char *kind, const char *status, const char *verdict) {
  memset(p, 0, sizeof *p);
  p->doc = htmlNewDocNoDtD(NULL, NULL);
  if (!p->doc) return -1;
  xmlCreateIntSubset(p->doc, BAD_CAST "html", NULL, NULL); /* <!DOCTYPE html> */
  xmlNodePtr html = xmlNewNode(NULL, BAD_CAST "html");
  xmlDocSetRootElement(p->doc, html);
  xmlNewProp(html, BAD_CAST "lang", BAD_CAST "en");
  xmlNodePtr head = report_el(html, "head", NULL);
  xmlNodePtr meta = report_el(head, "meta", NULL);
  report_attr(meta, "charset", "utf-8");
  meta = report_el(head, "meta", NULL);
  report_attr(meta, "name", "viewport");
  report_attr(meta, "content", "width=device-width, initial-scale=1");
  report_textf(report_el(head, "title", NULL), "%s: %s (%s)", kind, title, status);
  report_el_text(head, "style", NULL, STYLE); /* raw text in <style>: the serialiser does not escape it */
  p->body = report_el(html, "body", NULL);
  xmlNodePtr top = report_el(p->body, "header", "top");
  report_el_text(top, "div", "kind", kind);
  report_el_text(top, "h1", NULL, title);
  xmlNodePtr line = report_el(top, "div", "verdict");
  report_el_text(line, "span", "badge", status);
  char cls[80];
  snprintf(cls, sizeof cls, "badge %s", status);
  report_attr(line->children, "class", cls);
  report_text(line, verdict);
  p->main = report_el(p->body, "main", NULL);
  return p->main ? 0 : -1;
}

int report_page_write(ReportPage *p, const char *path, char *err, size_t errlen) {
  xmlChar *mem = NULL;
  int size = 0;
  htmlDocDumpMemoryFormat(p->doc, &mem, &size, 1);
  if (!mem || size <= 0) {
    xmlFree(mem);
    snprintf(err, errlen, "%s: the page could not be serialised (out of memory)", path);
    return -1;
  }
  FILE *f = fopen(path, "wb");
  if (!f) {
    snprintf(err, errlen, "%s: cannot write: %s", path, strerror(errno));
    xmlFree(mem);
    return -1;
  }
  fwrite(mem, 1, (size_t)size, f); /* a short write sets the stream's error: output_fclose reports it */
  xmlFree(mem);
  return output_fclose(f, path, err, errlen);
}

void report_page_free(ReportPage *p) {
  if (p->doc) xmlFreeDoc(p->doc);
  memset(p, 0, sizeof *p);
}
