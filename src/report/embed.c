/* embed.c (report): SVG plots inline and PNG images as data: URIs (see embed.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <glib.h>
#include <libxml/parser.h>
#include <libxml/tree.h>
#include <png.h>

#include "report/embed.h"
#include "util/file.h"

#define EMBED_MAX ((size_t)32 << 20) /* the largest file a page embeds */

char *report_base64(const unsigned char *data, size_t len) { return g_base64_encode(data, len); }

/* value with every "url(#" made "url(#PREFIX": a new string (g_free). */
static char *prefix_urls(const char *value, const char *prefix) {
  GString *s = g_string_new(NULL);
  const char *p = value, *hit;
  while ((hit = strstr(p, "url(#"))) {
    g_string_append_len(s, p, hit + 5 - p);
    g_string_append(s, prefix);
    p = hit + 5;
  }
  g_string_append(s, p);
  return g_string_free(s, FALSE);
}

/* Whether value has a url(...) that is not a reference into the document itself. */
static int outside_url(const char *value) {
  for (const char *p = value; (p = strstr(p, "url(")); p += 4) {
    const char *q = p + 4;
    while (*q == ' ' || *q == '\'' || *q == '"') q++;
    if (*q != '#') return 1;
  }
  return 0;
}

/* Makes the subtree's ids page-unique (id, href="#...", url(#...)) and drops what could run. */
static void sanitise(xmlNodePtr n, const char *prefix) {
  for (xmlNodePtr c = n->children, next; c; c = next) {
    next = c->next;
    if (c->type == XML_ELEMENT_NODE && (!xmlStrcasecmp(c->name, BAD_CAST "script") || !xmlStrcasecmp(c->name, BAD_CAST "style") ||
                                        !xmlStrcasecmp(c->name, BAD_CAST "foreignObject"))) {
      xmlUnlinkNode(c);
      xmlFreeNode(c);
    } else if (c->type == XML_ELEMENT_NODE) {
      sanitise(c, prefix);
    }
  }
  for (xmlAttrPtr a = n->properties, next; a; a = next) {
    next = a->next;
    if (!xmlStrncasecmp(a->name, BAD_CAST "on", 2)) { /* onload, onclick, ... */
      xmlRemoveProp(a);
      continue;
    }
    xmlChar *v = xmlNodeGetContent((xmlNodePtr)a);
    if (!v) continue;
    const char *value = (const char *)v;
    if ((!xmlStrcmp(a->name, BAD_CAST "href") && value[0] != '#') || outside_url(value)) { /* javascript:, http: */
      xmlFree(v);
      xmlRemoveProp(a);
      continue;
    }
    char *fixed = NULL;
    if (!xmlStrcmp(a->name, BAD_CAST "id")) fixed = g_strconcat(prefix, value, NULL);
    else if (!xmlStrcmp(a->name, BAD_CAST "href") && value[0] == '#') fixed = g_strconcat("#", prefix, value + 1, NULL);
    else if (strstr(value, "url(#")) fixed = prefix_urls(value, prefix);
    if (fixed) xmlSetNsProp(n, a->ns, a->name, BAD_CAST fixed);
    g_free(fixed);
    xmlFree(v);
  }
}

int report_svg(ReportPage *p, xmlNodePtr parent, const char *path, const char *label, char *err, size_t errlen) {
  char *buf = NULL, why[256];
  size_t len = 0;
  if (file_read(path, EMBED_MAX, &buf, &len, why, sizeof why)) {
    snprintf(err, errlen, "%s: %s", path, why);
    return -1;
  }
  xmlDocPtr svg = xmlReadMemory(buf, (int)len, path, NULL, XML_PARSE_NONET | XML_PARSE_NOBLANKS | XML_PARSE_NOERROR |
                                                               XML_PARSE_NOWARNING);
  free(buf);
  xmlNodePtr root = svg ? xmlDocGetRootElement(svg) : NULL;
  if (!root || xmlStrcmp(root->name, BAD_CAST "svg")) {
    snprintf(err, errlen, "%s: not an SVG file", path);
    xmlFreeDoc(svg);
    return -1;
  }
  char prefix[32];
  snprintf(prefix, sizeof prefix, "s%d-", ++p->nembed);
  sanitise(root, prefix);
  xmlUnsetProp(root, BAD_CAST "width"); /* the figure's width, the height from the viewBox */
  xmlUnsetProp(root, BAD_CAST "height");
  xmlNodePtr copy = xmlDocCopyNode(root, p->doc, 1);
  xmlFreeDoc(svg);
  if (!copy) {
    snprintf(err, errlen, "%s: out of memory", path);
    return -1;
  }
  report_attr(copy, "role", "img");
  report_attr(copy, "aria-label", label);
  xmlAddChild(parent, copy);
  return 0;
}

int report_png(xmlNodePtr parent, const char *path, const char *alt, char *err, size_t errlen) {
  char *buf = NULL, why[256];
  size_t len = 0;
  if (file_read(path, EMBED_MAX, &buf, &len, why, sizeof why)) {
    snprintf(err, errlen, "%s: %s", path, why);
    return -1;
  }
  png_image image;
  memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&image, buf, len)) { /* the signature and the header */
    snprintf(err, errlen, "%s: not a PNG file (%s)", path, image.message);
    free(buf);
    return -1;
  }
  const unsigned w = image.width, h = image.height;
  png_image_free(&image);
  char *b64 = report_base64((const unsigned char *)buf, len);
  free(buf);
  char *uri = b64 ? g_strconcat("data:image/png;base64,", b64, NULL) : NULL;
  g_free(b64);
  if (!uri) {
    snprintf(err, errlen, "%s: out of memory", path);
    return -1;
  }
  xmlNodePtr img = report_el(parent, "img", NULL);
  report_attr(img, "src", uri);
  g_free(uri);
  report_attr(img, "alt", alt);
  char n[24];
  snprintf(n, sizeof n, "%u", w);
  report_attr(img, "width", n);
  snprintf(n, sizeof n, "%u", h);
  report_attr(img, "height", n);
  return 0;
}
