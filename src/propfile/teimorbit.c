/* teimorbit.c: the TeimOrbit line grammar (see teimorbit.h). One pass over the lines; each
 * line is one of the forms the header lists, decided by its first character. */
#include "propfile/teimorbit.h"

#include <ctype.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "util/file.h"
#include "util/number.h"

/* The largest property file (a few kB in practice). */
#define TEIM_FILE_MAX ((size_t)4 << 20)
#define TEIM_MAX_ROWS 100000

typedef struct {
  const char *name;
  TeimFile *f;
  char *err;
  size_t errlen;
  int line;
  const char *start; /* the line being read */
  TeimTable *table;  /* the table whose rows come next, or NULL */
  char sub[TEIM_NAME];
} Parser;

static int fail(const Parser *p, const char *at, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int fail(const Parser *p, const char *at, const char *fmt, ...) {
  int col = 1;
  for (const char *c = p->start; at && c < at; c++) col += ((unsigned char)*c & 0xC0) != 0x80;
  const int k = snprintf(p->err, p->errlen, "%s:%d:%d: ", p->name, p->line, col);
  va_list ap;
  va_start(ap, fmt);
  if (k >= 0 && (size_t)k < p->errlen) vsnprintf(p->err + k, p->errlen - (size_t)k, fmt, ap);
  va_end(ap);
  for (char *c = p->err; *c; c++)
    if ((unsigned char)*c < 0x20) *c = ' ';
  return -1;
}

static const char *skip_blank(const char *s) {
  while (*s == ' ' || *s == '\t' || *s == '\r') s++;
  return s;
}

/* At the end of the line's content: nothing left but blanks or a comment. */
static int at_end(const char *s) {
  s = skip_blank(s);
  return *s == '\0' || *s == '$' || *s == '!';
}

/* A NAME of letters, digits and '_' into out (upper case); its length, or 0. */
static size_t read_name(const char *s, char *out, size_t size, int lower) {
  size_t n = 0;
  while (isalnum((unsigned char)s[n]) || s[n] == '_' || s[n] == '.') n++;
  if (n == 0 || n >= size) return 0;
  for (size_t i = 0; i < n; i++) out[i] = (char)(lower ? tolower((unsigned char)s[i]) : toupper((unsigned char)s[i]));
  out[n] = '\0';
  return n;
}

/* 'text' (Adams writes '' for a quote inside); the bytes taken, or 0 when unterminated. */
static size_t read_quoted(const char *s, char *out, size_t size) {
  size_t i = 1, o = 0;
  for (;;) {
    if (s[i] == '\0') return 0;
    if (s[i] == '\'' && s[i + 1] == '\'') {
      if (o + 1 < size) out[o++] = '\'';
      i += 2;
      continue;
    }
    if (s[i] == '\'') break;
    if (o + 1 < size) out[o++] = s[i];
    i++;
  }
  out[o] = '\0';
  return i + 1;
}

static int add_block(Parser *p, const char *s) {
  TeimFile *f = p->f;
  char name[TEIM_NAME];
  const size_t n = read_name(s + 1, name, sizeof name, 0);
  if (n == 0 || s[1 + n] != ']') return fail(p, s, "a block is [NAME]: letters, digits and '_'");
  if (!at_end(s + 2 + n)) return fail(p, s + 2 + n, "nothing may follow [%s] on its line", name);
  TeimBlock *grown = realloc(f->block, (size_t)(f->nblock + 1) * sizeof *grown);
  if (!grown) return fail(p, s, "out of memory");
  f->block = grown;
  TeimBlock *b = &f->block[f->nblock++];
  memset(b, 0, sizeof *b);
  memcpy(b->name, name, n + 1);
  b->line = p->line, b->col = (int)(s - p->start) + 1;
  p->table = NULL, p->sub[0] = '\0';
  return 0;
}

static TeimBlock *current(Parser *p, const char *s) {
  if (p->f->nblock == 0) {
    fail(p, s, "a value before the first [BLOCK]");
    return NULL;
  }
  return &p->f->block[p->f->nblock - 1];
}

static TeimTable *add_table(Parser *p, TeimBlock *b, const char *s) {
  TeimTable *grown = realloc(b->table, (size_t)(b->ntable + 1) * sizeof *grown);
  if (!grown) {
    fail(p, s, "out of memory");
    return NULL;
  }
  b->table = grown;
  TeimTable *t = &b->table[b->ntable++];
  memset(t, 0, sizeof *t);
  snprintf(t->sub, sizeof t->sub, "%s", p->sub);
  t->line = p->line, t->col = (int)(s - p->start) + 1;
  return t;
}

/* {col col ...}: a new table's header. */
static int add_header(Parser *p, const char *s) {
  TeimBlock *b = current(p, s);
  TeimTable *t = b ? add_table(p, b, s) : NULL;
  if (!t) return -1;
  const char *c = skip_blank(s + 1);
  while (*c && *c != '}') {
    if (t->ncol == TEIM_MAX_COLS) return fail(p, c, "a table has at most %d columns", TEIM_MAX_COLS);
    const size_t n = read_name(c, t->name[t->ncol], sizeof t->name[0], 1);
    if (n == 0) return fail(p, c, "a column name is letters, digits and '_'");
    t->ncol++;
    c = skip_blank(c + n);
  }
  if (*c != '}') return fail(p, c, "the table header has no closing '}'");
  if (t->ncol == 0) return fail(p, s, "a table header names its columns: {disp force}");
  if (!at_end(c + 1)) return fail(p, c + 1, "nothing may follow the table header on its line");
  p->table = t;
  return 0;
}

/* (NAME): a sub-block; the tables after it carry its name. */
static int add_sub(Parser *p, const char *s) {
  if (!current(p, s)) return -1;
  const size_t n = read_name(s + 1, p->sub, sizeof p->sub, 0);
  if (n == 0 || s[1 + n] != ')') return fail(p, s, "a sub-block is (NAME): letters, digits and '_'");
  if (!at_end(s + 2 + n)) return fail(p, s + 2 + n, "nothing may follow (%s) on its line", p->sub);
  p->table = NULL;
  return 0;
}

/* KEY = VALUE. */
static int add_entry(Parser *p, const char *s) {
  TeimBlock *b = current(p, s);
  if (!b) return -1;
  TeimEntry e;
  memset(&e, 0, sizeof e);
  const size_t n = read_name(s, e.key, sizeof e.key, 0);
  const char *eq = skip_blank(s + n);
  if (n == 0 || *eq != '=') return fail(p, s, "expected KEY = VALUE, a [BLOCK], a (SUB_BLOCK), a {header} or a row of numbers");
  if (teim_entry(b, e.key)) return fail(p, s, "%s is given twice in [%s]", e.key, b->name);
  const char *v = skip_blank(eq + 1);
  e.line = p->line, e.col = (int)(s - p->start) + 1, e.value_col = (int)(v - p->start) + 1;
  size_t taken;
  if (*v == '\'') {
    e.is_text = 1;
    taken = read_quoted(v, e.text, sizeof e.text);
    if (taken == 0) return fail(p, v, "the text has no closing quote");
  } else {
    taken = number_scan(v, &e.number);
    if (taken == 0) return fail(p, v, "%s: expected a decimal number or a 'quoted text'", e.key);
  }
  if (!at_end(v + taken)) return fail(p, v + taken, "%s: unexpected text after the value", e.key);
  TeimEntry *grown = realloc(b->entry, (size_t)(b->nentry + 1) * sizeof *grown);
  if (!grown) return fail(p, s, "out of memory");
  b->entry = grown;
  b->entry[b->nentry++] = e;
  p->table = NULL;
  return 0;
}

/* A row of numbers (a table without a header takes its width from its first row). */
static int add_row(Parser *p, const char *s) {
  TeimBlock *b = current(p, s);
  if (!b) return -1;
  double v[TEIM_MAX_COLS];
  int n = 0;
  const char *c = s;
  while (!at_end(c)) {
    c = skip_blank(c);
    if (n == TEIM_MAX_COLS) return fail(p, c, "a row has at most %d numbers", TEIM_MAX_COLS);
    const size_t k = number_scan(c, &v[n]);
    if (k == 0 || (c[k] && !strchr(" \t\r$!,", c[k]))) return fail(p, c, "expected a decimal number");
    n++;
    c += k;
    if (*c == ',') c++; /* some writers separate with commas */
  }
  if (p->table && p->table->text) return fail(p, s, "a row of numbers in a table of text lines");
  if (!p->table && !(p->table = add_table(p, b, s))) return -1;
  TeimTable *t = p->table;
  if (t->ncol == 0) t->ncol = n; /* no {header}: the first row says how wide the table is */
  if (n != t->ncol) return fail(p, s, "this row has %d numbers, the table %d columns", n, t->ncol);
  if (t->nrow == TEIM_MAX_ROWS) return fail(p, s, "a table has at most %d rows", TEIM_MAX_ROWS);
  double *grown = realloc(t->v, (size_t)(t->nrow + 1) * (size_t)t->ncol * sizeof *grown);
  int *lines = grown ? realloc(t->row_line, (size_t)(t->nrow + 1) * sizeof *lines) : NULL;
  if (grown) t->v = grown;
  if (lines) t->row_line = lines;
  if (!grown || !lines) return fail(p, s, "out of memory");
  memcpy(t->v + (size_t)t->nrow * (size_t)t->ncol, v, (size_t)n * sizeof *v);
  t->row_line[t->nrow++] = p->line;
  return 0;
}

/* 'text' alone on a line: a row of a text table (comments), kept only as a count. */
static int add_text_row(Parser *p, const char *s) {
  char text[TEIM_TEXT];
  const size_t n = read_quoted(s, text, sizeof text);
  if (n == 0) return fail(p, s, "the text has no closing quote");
  if (!at_end(s + n)) return fail(p, s + n, "unexpected text after the quoted line");
  TeimBlock *b = current(p, s);
  if (!b) return -1;
  if (p->table && !p->table->text && p->table->nrow > 0) return fail(p, s, "a line of text in a table of numbers");
  if (!p->table && !(p->table = add_table(p, b, s))) return -1;
  p->table->text = 1;
  p->table->nrow++;
  return 0;
}

static int parse_line(Parser *p, const char *s) {
  s = skip_blank(s);
  if (at_end(s)) return 0;
  switch (*s) {
    case '[': return add_block(p, s);
    case '(': return add_sub(p, s);
    case '{': return add_header(p, s);
    case '\'': return add_text_row(p, s);
    default: break;
  }
  if (isdigit((unsigned char)*s) || *s == '-' || *s == '+' || *s == '.') return add_row(p, s);
  if (isalpha((unsigned char)*s) || *s == '_') return add_entry(p, s);
  return fail(p, s, "unexpected character");
}

int teim_parse(const char *name, const char *text, size_t len, TeimFile *f, char *err, size_t errlen) {
  memset(f, 0, sizeof *f);
  Parser p = {name, f, err, errlen, 0, NULL, NULL, ""};
  f->file = malloc(strlen(name) + 1);
  char *copy = malloc(len + 1);
  if (!f->file || !copy) {
    free(copy);
    teim_free(f);
    snprintf(err, errlen, "%s: out of memory", name);
    return -1;
  }
  strcpy(f->file, name);
  memcpy(copy, text, len);
  copy[len] = '\0';
  int rc = 0;
  for (char *line = copy, *next; rc == 0 && line <= copy + len; line = next) {
    char *nl = memchr(line, '\n', (size_t)(copy + len - line));
    next = nl ? nl + 1 : copy + len + 1;
    if (nl) *nl = '\0';
    p.line++;
    p.start = line;
    if (strlen(line) != (size_t)((nl ? nl : copy + len) - line))
      rc = fail(&p, line + strlen(line), "a NUL byte: not a text file");
    else
      rc = parse_line(&p, line);
  }
  free(copy);
  if (rc == 0 && f->nblock == 0) {
    snprintf(err, errlen, "%s:1:1: no [BLOCK]: not a TeimOrbit property file", name);
    rc = -1;
  }
  if (rc) teim_free(f);
  return rc;
}

int teim_read(const char *path, TeimFile *f, char *err, size_t errlen) {
  char *text, why[128];
  size_t len;
  memset(f, 0, sizeof *f);
  if (file_read(path, TEIM_FILE_MAX, &text, &len, why, sizeof why)) {
    snprintf(err, errlen, "%s: cannot read: %s", path, why);
    return -1;
  }
  const int rc = teim_parse(path, text, len, f, err, errlen);
  free(text);
  return rc;
}

void teim_free(TeimFile *f) {
  for (int i = 0; i < f->nblock; i++) {
    for (int k = 0; k < f->block[i].ntable; k++) {
      free(f->block[i].table[k].v);
      free(f->block[i].table[k].row_line);
    }
    free(f->block[i].table);
    free(f->block[i].entry);
  }
  free(f->block);
  free(f->file);
  memset(f, 0, sizeof *f);
}

const TeimBlock *teim_block(const TeimFile *f, const char *name) {
  for (int i = 0; i < f->nblock; i++)
    if (strcasecmp(f->block[i].name, name) == 0) return &f->block[i];
  return NULL;
}

const TeimEntry *teim_entry(const TeimBlock *b, const char *key) {
  for (int i = 0; b && i < b->nentry; i++)
    if (strcasecmp(b->entry[i].key, key) == 0) return &b->entry[i];
  return NULL;
}
