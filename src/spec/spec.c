/* spec.c: reads a rig file into a SpecNode tree that remembers where every value came from.
 *
 * libyaml does the parsing: a first pass over its events rejects what rig files do not use
 * (anchors, aliases, a second document) with exact positions, then its document API builds
 * the node graph that is copied here into SpecNode trees with 1-based line/column.
 * `--set path=value` overrides replace subtrees and tag them with their assignment text.
 * The typed getters turn every problem into one line "FILE:LINE:COL: message" in a
 * SpecError; nothing here knows what a rig is. */
#define _POSIX_C_SOURCE 200809L

#include "spec/spec.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <yaml.h>

#include "util/file.h"
#include "util/number.h"

/* Rig files are a few levels deep; this only stops runaway nesting. */
#define SPEC_MAX_DEPTH 100
/* The largest rig file or included file: 4 MiB (rig files are a few kB; libyaml needs about
 * 0.3 s a MiB for a long flow list, so this also bounds the time to read one). */
#define SPEC_FILE_MAX ((size_t)4 << 20)
/* Longest piece of a value quoted back in a message. */
#define SPEC_QUOTE_MAX 48

struct Spec {
  char *file;      /* name used as FILE in messages */
  SpecNode *root;  /* always a map */
  char **origins;  /* the --set texts that nodes point at */
  int norigins;
  char **includes; /* the included files' paths that nodes point at */
  int nincludes;
};

#define SPEC_MAX_INCLUDE_DEPTH 8

/* ---- small helpers ------------------------------------------------------------------------ */

static char *dup_n(const char *text, size_t len) {
  char *copy = malloc(len + 1);
  if (copy) {
    memcpy(copy, text, len);
    copy[len] = '\0';
  }
  return copy;
}

static char *dup_str(const char *text) { return dup_n(text, strlen(text)); }

static void node_free(SpecNode *node) {
  if (!node)
    return;
  for (int i = 0; i < node->n; i++) {
    if (node->keys)
      node_free(node->keys[i]);
    if (node->items)
      node_free(node->items[i]);
  }
  free(node->keys);
  free(node->items);
  free(node->text);
  free(node);
}

/* At most SPEC_QUOTE_MAX bytes of `text` into buf, ending in "..." when cut, control
 * characters escaped as \xNN (texts may come from files that are not rig files at all). */
static const char *abbrev(const char *text, char *buf, size_t size) {
  return file_excerpt(text, strlen(text), SPEC_QUOTE_MAX, buf, size);
}

/* "a map", "a sequence", "string '5'", "an empty value", "'abc'": what a node holds. */
static const char *describe(const SpecNode *node, char *buf, size_t size) {
  char text[SPEC_QUOTE_MAX + 4];
  if (!node)
    snprintf(buf, size, "nothing");
  else if (node->kind == SPEC_MAP)
    snprintf(buf, size, "a map");
  else if (node->kind == SPEC_SEQ)
    snprintf(buf, size, "a sequence");
  else if (node->quoted)
    snprintf(buf, size, "string '%s'", abbrev(node->text, text, sizeof text));
  else if (!node->text[0])
    snprintf(buf, size, "an empty value");
  else
    snprintf(buf, size, "'%s'", abbrev(node->text, text, sizeof text));
  return buf;
}

/* ---- errors ------------------------------------------------------------------------------- */

/* Writes "--set TEXT: msg", "FILE:LINE:COL: msg" or "FILE: msg" as one line. */
static void fail_v(SpecError *err, const char *file, const char *origin, int line, int col,
                   const char *fmt, va_list ap) {
  if (!err)
    return;
  size_t size = sizeof err->msg;
  int k;
  if (origin)
    k = snprintf(err->msg, size, "--set %s: ", origin);
  else if (line > 0)
    k = snprintf(err->msg, size, "%s:%d:%d: ", file, line, col);
  else
    k = snprintf(err->msg, size, "%s: ", file);
  if (k < 0)
    k = 0;
  if ((size_t)k >= size)
    k = (int)size - 1;
  vsnprintf(err->msg + k, size - (size_t)k, fmt, ap);
  for (char *p = err->msg; *p; p++) /* keep it one line whatever the texts held */
    if ((unsigned char)*p < 0x20 || *p == 0x7f)
      *p = ' ';
}

static int fail_at(SpecError *err, const char *file, const char *origin, int line, int col,
                   const char *fmt, ...) __attribute__((format(printf, 6, 7)));
static int fail_at(SpecError *err, const char *file, const char *origin, int line, int col,
                   const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fail_v(err, file, origin, line, col, fmt, ap);
  va_end(ap);
  return -1;
}

int spec_fail(SpecError *err, const Spec *s, const SpecNode *node, const char *fmt, ...) {
  const char *file = node && node->file ? node->file : s && s->file ? s->file : "(rig file)";
  va_list ap;
  va_start(ap, fmt);
  if (node)
    fail_v(err, file, node->origin, node->line, node->col, fmt, ap);
  else
    fail_v(err, file, NULL, 0, 0, fmt, ap);
  va_end(ap);
  return -1;
}

/* ---- did you mean ------------------------------------------------------------------------- */

int spec_edit_distance(const char *a, const char *b) {
  size_t la = strlen(a), lb = strlen(b);
  int *row = malloc((lb + 1) * sizeof *row);
  if (!row)
    return INT_MAX;
  for (size_t j = 0; j <= lb; j++)
    row[j] = (int)j;
  for (size_t i = 1; i <= la; i++) {
    int diag = row[0]; /* row[i-1][j-1] */
    row[0] = (int)i;
    for (size_t j = 1; j <= lb; j++) {
      int up = row[j];
      int best = diag + (a[i - 1] != b[j - 1]);
      if (up + 1 < best)
        best = up + 1;
      if (row[j - 1] + 1 < best)
        best = row[j - 1] + 1;
      row[j] = best;
      diag = up;
    }
  }
  int d = row[lb];
  free(row);
  return d;
}

/* Tracks the closest candidate to `word`, for "(did you mean 'x'?)". */
typedef struct {
  const char *word;
  const char *best;
  int best_d;
} Nearest;

static void nearest_init(Nearest *near, const char *word) {
  near->word = word;
  near->best = NULL;
  near->best_d = INT_MAX;
}

/* A candidate counts if it is within max(2, len/3) edits and is not a complete rewrite. */
static void nearest_try(Nearest *near, const char *cand) {
  int lw = (int)strlen(near->word), lc = (int)strlen(cand);
  int d = spec_edit_distance(near->word, cand);
  int limit = lw / 3 > 2 ? lw / 3 : 2;
  if (d <= limit && d < (lw > lc ? lw : lc) && d < near->best_d) {
    near->best = cand;
    near->best_d = d;
  }
}

/* " (did you mean 'x'?)" or "". */
static const char *nearest_hint(const Nearest *near, char *buf, size_t size) {
  char text[SPEC_QUOTE_MAX + 4];
  if (near->best)
    snprintf(buf, size, " (did you mean '%s'?)", abbrev(near->best, text, sizeof text));
  else
    buf[0] = '\0';
  return buf;
}

/* "a", "a or b", "a, b or c" into buf; ends in "..." if it does not fit. */
static const char *choice_list(const char *const *choices, const char *last_sep, char *buf,
                               size_t size) {
  size_t len = 0;
  int count = 0;
  buf[0] = '\0';
  while (choices[count])
    count++;
  for (int i = 0; i < count; i++) {
    const char *sep = i == 0 ? "" : i == count - 1 ? last_sep : ", ";
    size_t need = strlen(sep) + strlen(choices[i]);
    if (len + need + 4 >= size) {
      memcpy(buf + len, "...", 4);
      break;
    }
    len += (size_t)snprintf(buf + len, size - len, "%s%s", sep, choices[i]);
  }
  return buf;
}

/* ---- reading YAML ------------------------------------------------------------------------- */

/* Where converted nodes come from, and where their errors go. */
typedef struct {
  const char *file;   /* FILE in messages */
  const char *origin; /* the --set text when parsing an override value, else NULL */
  int line, col;      /* with origin: the position every new node takes */
  const char *buf;    /* the text being parsed (for reader error offsets) */
  size_t len;
  SpecError *err;
  const char *node_file; /* NULL in the rig file itself; the included file's path otherwise */
  char ***includes;   /* where included paths are kept (NULL: !include not allowed here) */
  int *nincludes;
  int include_depth;
} Conv;

static int conv_parse(const Conv *c, SpecNode **out);

static int conv_fail(const Conv *c, const yaml_mark_t *mark, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static int conv_fail(const Conv *c, const yaml_mark_t *mark, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  if (c->origin)
    fail_v(c->err, c->file, c->origin, 0, 0, fmt, ap);
  else if (mark)
    fail_v(c->err, c->file, NULL, (int)mark->line + 1, (int)mark->column + 1, fmt, ap);
  else
    fail_v(c->err, c->file, NULL, 0, 0, fmt, ap);
  va_end(ap);
  return -1;
}

/* libyaml's own explanation of why the text is not YAML. */
static int conv_yaml_problem(const Conv *c, const yaml_parser_t *p) {
  const char *what = c->origin ? "YAML syntax error in the value" : "YAML syntax error";
  const char *problem = p->problem ? p->problem : "unknown problem";
  if (p->error == YAML_MEMORY_ERROR)
    return conv_fail(c, NULL, "out of memory while reading YAML");
  if (p->error == YAML_READER_ERROR) {
    yaml_mark_t at = {0, 0, 0}; /* libyaml gives a byte offset only: count lines to it */
    for (size_t i = 0; i < p->problem_offset && i < c->len; i++) {
      if (c->buf[i] == '\n') {
        at.line++;
        at.column = 0;
      } else {
        at.column++;
      }
    }
    return conv_fail(c, &at, "not readable as YAML text: %s", problem);
  }
  if (p->problem_mark.index < c->len && c->buf[p->problem_mark.index] == '\t')
    return conv_fail(c, &p->problem_mark, "%s: %s (a tab: YAML indents with spaces only)", what,
                     problem);
  if (p->context && !c->origin)
    return conv_fail(c, &p->problem_mark, "%s: %s (%s at line %d)", what, problem, p->context,
                     (int)p->context_mark.line + 1);
  if (p->context)
    return conv_fail(c, &p->problem_mark, "%s: %s (%s)", what, problem, p->context);
  return conv_fail(c, &p->problem_mark, "%s: %s", what, problem);
}

/* Event pass: syntax, anchors, aliases, nesting depth, and how many documents there are. -1 on
 * error. */
static int conv_scan(const Conv *c, int *ndocs) {
  yaml_parser_t p;
  yaml_event_t ev;
  int rc = 0, done = 0, depth = 0;
  *ndocs = 0;
  if (!yaml_parser_initialize(&p))
    return conv_fail(c, NULL, "out of memory while reading YAML");
  yaml_parser_set_input_string(&p, (const unsigned char *)c->buf, c->len);
  while (!done && rc == 0) {
    if (!yaml_parser_parse(&p, &ev)) {
      rc = conv_yaml_problem(c, &p);
      break;
    }
    const unsigned char *anchor = NULL;
    const char *sigil = "&";
    switch (ev.type) {
    case YAML_STREAM_END_EVENT: done = 1; break;
    case YAML_DOCUMENT_START_EVENT:
      if (++*ndocs == 2)
        rc = conv_fail(c, &ev.start_mark, "more than one YAML document (a rig file holds one)");
      break;
    case YAML_ALIAS_EVENT: anchor = ev.data.alias.anchor; sigil = "*"; break;
    case YAML_SCALAR_EVENT: anchor = ev.data.scalar.anchor; break;
    case YAML_SEQUENCE_START_EVENT: anchor = ev.data.sequence_start.anchor; depth++; break;
    case YAML_MAPPING_START_EVENT: anchor = ev.data.mapping_start.anchor; depth++; break;
    case YAML_SEQUENCE_END_EVENT:
    case YAML_MAPPING_END_EVENT: depth--; break;
    default: break;
    }
    if (depth > SPEC_MAX_DEPTH && rc == 0) /* block nesting, as soon as the parser gets there */
      rc = conv_fail(c, &ev.start_mark, "nested more than %d levels deep", SPEC_MAX_DEPTH);
    if (anchor && rc == 0)
      rc = conv_fail(c, &ev.start_mark,
                     "anchors and aliases are not supported (found '%s%s'); write the values "
                     "out in full", sigil, (const char *)anchor);
    yaml_event_delete(&ev);
  }
  yaml_parser_delete(&p);
  return rc;
}

static SpecNode *conv_new(const Conv *c, SpecKind kind, const yaml_mark_t *mark) {
  SpecNode *node = calloc(1, sizeof *node);
  if (!node)
    return NULL;
  node->kind = kind;
  node->origin = c->origin;
  node->file = c->node_file;
  node->line = c->origin ? c->line : (int)mark->line + 1;
  node->col = c->origin ? c->col : (int)mark->column + 1;
  return node;
}

static int conv_node(const Conv *c, yaml_document_t *doc, yaml_node_t *yn, int depth,
                     SpecNode **out);

static int conv_scalar(const Conv *c, yaml_node_t *yn, SpecNode *node) {
  const char *value = (const char *)yn->data.scalar.value;
  size_t len = yn->data.scalar.length;
  yaml_scalar_style_t style = yn->data.scalar.style;
  if (memchr(value, '\0', len))
    return conv_fail(c, &yn->start_mark, "a NUL character in a value is not supported");
  node->text = dup_n(value, len);
  if (!node->text)
    return conv_fail(c, &yn->start_mark, "out of memory");
  /* YAML only resolves plain scalars to numbers/booleans; the rest are always strings. */
  node->quoted = style != YAML_PLAIN_SCALAR_STYLE && style != YAML_ANY_SCALAR_STYLE;
  return 0;
}

static int conv_seq(const Conv *c, yaml_document_t *doc, yaml_node_t *yn, int depth,
                    SpecNode *node) {
  yaml_node_item_t *start = yn->data.sequence.items.start, *top = yn->data.sequence.items.top;
  node->items = calloc((size_t)(top - start) + 1, sizeof *node->items);
  if (!node->items)
    return conv_fail(c, &yn->start_mark, "out of memory");
  for (yaml_node_item_t *id = start; id < top; id++) {
    if (conv_node(c, doc, yaml_document_get_node(doc, *id), depth + 1, &node->items[node->n]))
      return -1;
    node->n++;
  }
  return 0;
}

static int conv_map(const Conv *c, yaml_document_t *doc, yaml_node_t *yn, int depth,
                    SpecNode *node) {
  yaml_node_pair_t *start = yn->data.mapping.pairs.start, *top = yn->data.mapping.pairs.top;
  size_t count = (size_t)(top - start) + 1;
  node->keys = calloc(count, sizeof *node->keys);
  node->items = calloc(count, sizeof *node->items);
  if (!node->keys || !node->items)
    return conv_fail(c, &yn->start_mark, "out of memory");
  for (yaml_node_pair_t *pair = start; pair < top; pair++) {
    yaml_node_t *yk = yaml_document_get_node(doc, pair->key);
    char what[64];
    SpecNode *key = NULL, *value = NULL;
    if (!yk)
      return conv_fail(c, &yn->start_mark, "malformed YAML document");
    if (conv_node(c, doc, yk, depth + 1, &key))
      return -1;
    if (key->kind != SPEC_SCALAR) {
      conv_fail(c, &yk->start_mark, "map keys must be single values, got %s",
                describe(key, what, sizeof what));
      node_free(key);
      return -1;
    }
    for (int i = 0; i < node->n; i++) {
      if (strcmp(node->keys[i]->text, key->text) == 0) {
        char text[SPEC_QUOTE_MAX + 4];
        if (c->origin)
          conv_fail(c, &yk->start_mark, "duplicate key '%s'",
                    abbrev(key->text, text, sizeof text));
        else
          conv_fail(c, &yk->start_mark, "duplicate key '%s' (first at line %d)",
                    abbrev(key->text, text, sizeof text), node->keys[i]->line);
        node_free(key);
        return -1;
      }
    }
    if (conv_node(c, doc, yaml_document_get_node(doc, pair->value), depth + 1, &value)) {
      node_free(key);
      return -1;
    }
    node->keys[node->n] = key;
    node->items[node->n] = value;
    node->n++;
  }
  return 0;
}

/* `!include PATH`: the tree of another YAML file, PATH relative to the including file. */
static int conv_include(const Conv *c, yaml_node_t *yn, SpecNode **out) {
  if (!c->includes)
    return conv_fail(c, &yn->start_mark, "!include is not allowed here");
  if (yn->type != YAML_SCALAR_NODE)
    return conv_fail(c, &yn->start_mark, "!include takes a file name");
  if (c->include_depth >= SPEC_MAX_INCLUDE_DEPTH)
    return conv_fail(c, &yn->start_mark, "!include nested more than %d deep (a cycle?)",
                     SPEC_MAX_INCLUDE_DEPTH);
  const char *name = (const char *)yn->data.scalar.value;
  const char *slash = strrchr(c->file, '/');
  size_t dir = (name[0] != '/' && slash) ? (size_t)(slash - c->file + 1) : 0;
  char *path = malloc(dir + strlen(name) + 1);
  char **grown = realloc(*c->includes, (size_t)(*c->nincludes + 1) * sizeof *grown);
  if (!path || !grown) {
    free(path);
    return conv_fail(c, &yn->start_mark, "out of memory");
  }
  memcpy(path, c->file, dir);
  strcpy(path + dir, name);
  *c->includes = grown;
  (*c->includes)[(*c->nincludes)++] = path; /* owned by the Spec from here on */
  char *buf, why[128];
  size_t len;
  if (file_read(path, SPEC_FILE_MAX, &buf, &len, why, sizeof why))
    return conv_fail(c, &yn->start_mark, "cannot read the included file %s: %s", path, why);
  Conv n = {path, NULL, 0, 0, buf, len, c->err, path, c->includes, c->nincludes, c->include_depth + 1};
  int rc = conv_parse(&n, out);
  free(buf);
  if (rc == 0 && !*out)
    rc = conv_fail(c, &yn->start_mark, "the included file %s is empty", path);
  if (rc == 0 && (*out)->kind == SPEC_SCALAR) { /* not a YAML tree: say so without quoting it */
    node_free(*out);
    *out = NULL;
    rc = conv_fail(c, &yn->start_mark, "the included file %s holds a single value, not a map or a list", path);
  }
  return rc;
}

/* Copies the libyaml node `yn` into a new SpecNode tree at *out. -1 (and *out NULL) on error. */
static int conv_node(const Conv *c, yaml_document_t *doc, yaml_node_t *yn, int depth,
                     SpecNode **out) {
  static const SpecKind kinds[] = {[YAML_SCALAR_NODE] = SPEC_SCALAR,
                                   [YAML_SEQUENCE_NODE] = SPEC_SEQ,
                                   [YAML_MAPPING_NODE] = SPEC_MAP};
  int rc;
  *out = NULL;
  if (!yn || (yn->type != YAML_SCALAR_NODE && yn->type != YAML_SEQUENCE_NODE &&
              yn->type != YAML_MAPPING_NODE))
    return conv_fail(c, NULL, "malformed YAML document");
  if (depth > SPEC_MAX_DEPTH)
    return conv_fail(c, &yn->start_mark, "nested more than %d levels deep", SPEC_MAX_DEPTH);
  if (yn->tag && strcmp((const char *)yn->tag, "!include") == 0)
    return conv_include(c, yn, out);
  SpecNode *node = conv_new(c, kinds[yn->type], &yn->start_mark);
  if (!node)
    return conv_fail(c, &yn->start_mark, "out of memory");
  if (yn->type == YAML_SCALAR_NODE)
    rc = conv_scalar(c, yn, node);
  else if (yn->type == YAML_SEQUENCE_NODE)
    rc = conv_seq(c, doc, yn, depth, node);
  else
    rc = conv_map(c, doc, yn, depth, node);
  if (rc) {
    node_free(node);
    return -1;
  }
  *out = node;
  return 0;
}

/* Flow collections ([ and {) nested deeper than SPEC_MAX_DEPTH, refused before libyaml sees
 * the text: its scanner takes time quadratic in the flow depth (100,000 nested '[' took a
 * minute to reach conv_node's depth limit). Brackets inside quoted scalars and comments do not
 * count; those inside plain or block scalars do, which can only refuse a text holding more
 * than SPEC_MAX_DEPTH unclosed brackets in its values. Block nesting needs indentation, which
 * libyaml handles in linear time, and is limited in conv_node. */
static int conv_prescan(const Conv *c) {
  int depth = 0;
  char quote = 0, last = 0; /* the open quote; the last non-blank character on this line */
  yaml_mark_t at = {0, 0, 0};
  for (size_t i = 0; i < c->len; i++) {
    const char ch = c->buf[i];
    if (((unsigned char)ch & 0xC0) != 0x80) at.column++; /* columns count characters */
    if (ch == '\n') {
      at.line++, at.column = 0, last = 0;
      continue;
    }
    if (quote == '\'') {
      if (ch == '\'' && i + 1 < c->len && c->buf[i + 1] == '\'') i++, at.column++; /* '' */
      else if (ch == '\'') quote = 0;
      continue;
    }
    if (quote == '"') {
      if (ch == '\\' && i + 1 < c->len && c->buf[i + 1] != '\n') i++, at.column++;
      else if (ch == '"') quote = 0;
      continue;
    }
    if (ch == ' ' || ch == '\t' || ch == '\r') continue;
    if (ch == '#' && (i == 0 || c->buf[i - 1] == ' ' || c->buf[i - 1] == '\t' || c->buf[i - 1] == '\n')) {
      while (i + 1 < c->len && c->buf[i + 1] != '\n') i++; /* a comment, to the end of the line */
      continue;
    }
    if ((ch == '\'' || ch == '"') && (!last || strchr(":-[{,?", last))) quote = ch;
    if ((ch == '[' || ch == '{') && ++depth > SPEC_MAX_DEPTH) {
      yaml_mark_t mark = at;
      mark.column--; /* conv_fail adds 1 */
      return conv_fail(c, &mark, "nested more than %d levels deep", SPEC_MAX_DEPTH);
    }
    if ((ch == ']' || ch == '}') && depth > 0) depth--;
    last = ch;
  }
  return 0;
}

/* Parses c->buf into *out (NULL when the text holds no document at all). */
static int conv_parse(const Conv *c, SpecNode **out) {
  yaml_parser_t p;
  yaml_document_t doc;
  int ndocs, rc = 0;
  *out = NULL;
  if (conv_prescan(c) || conv_scan(c, &ndocs))
    return -1;
  if (ndocs == 0)
    return 0;
  if (!yaml_parser_initialize(&p))
    return conv_fail(c, NULL, "out of memory while reading YAML");
  yaml_parser_set_input_string(&p, (const unsigned char *)c->buf, c->len);
  if (!yaml_parser_load(&p, &doc)) {
    rc = conv_yaml_problem(c, &p);
  } else {
    yaml_node_t *root = yaml_document_get_root_node(&doc);
    if (root)
      rc = conv_node(c, &doc, root, 0, out);
    yaml_document_delete(&doc);
  }
  yaml_parser_delete(&p);
  return rc;
}

/* ---- loading ------------------------------------------------------------------------------ */

static void free_paths(char **paths, int n) {
  for (int i = 0; i < n; i++)
    free(paths[i]);
  free(paths);
}

static Spec *load_buffer(const char *name, const char *buf, size_t len, SpecError *err) {
  char **includes = NULL;
  int nincludes = 0;
  Conv c = {name, NULL, 0, 0, buf, len, err, NULL, &includes, &nincludes, 0};
  SpecNode *root;
  char what[SPEC_QUOTE_MAX + 32];
  if (conv_parse(&c, &root)) {
    free_paths(includes, nincludes);
    return NULL;
  }
  if (!root || (root->kind == SPEC_SCALAR && !root->quoted && !root->text[0])) {
    node_free(root);
    free_paths(includes, nincludes);
    fail_at(err, name, NULL, 1, 1, "empty rig file");
    return NULL;
  }
  if (root->kind != SPEC_MAP) {
    char text[24];
    if (root->kind == SPEC_SCALAR) /* likely not a rig file at all: quote only its start */
      snprintf(what, sizeof what, "a single value ('%s')",
               file_excerpt(root->text, strlen(root->text), 12, text, sizeof text));
    else
      describe(root, what, sizeof what);
    fail_at(err, name, NULL, root->line, root->col, "expected a map of keys at the top of the rig file, got %s",
            what);
    node_free(root);
    free_paths(includes, nincludes);
    return NULL;
  }
  Spec *s = calloc(1, sizeof *s);
  if (s)
    s->file = dup_str(name);
  if (!s || !s->file) {
    free(s);
    node_free(root);
    free_paths(includes, nincludes);
    fail_at(err, name, NULL, 0, 0, "out of memory");
    return NULL;
  }
  s->root = root;
  s->includes = includes;
  s->nincludes = nincludes;
  return s;
}

Spec *spec_load_string(const char *name, const char *yaml, SpecError *err) {
  if (!name)
    name = "(string)";
  if (!yaml) {
    fail_at(err, name, NULL, 0, 0, "no text given");
    return NULL;
  }
  return load_buffer(name, yaml, strlen(yaml), err);
}

Spec *spec_load(const char *path, SpecError *err) {
  char *buf;
  size_t len;
  if (!path) {
    fail_at(err, "(rig file)", NULL, 0, 0, "no file name given");
    return NULL;
  }
  char why[128];
  if (file_read(path, SPEC_FILE_MAX, &buf, &len, why, sizeof why)) {
    fail_at(err, path, NULL, 0, 0, "cannot read: %s", why);
    return NULL;
  }
  Spec *s = load_buffer(path, buf, len, err);
  free(buf);
  return s;
}

void spec_free(Spec *s) {
  if (!s)
    return;
  node_free(s->root);
  for (int i = 0; i < s->norigins; i++)
    free(s->origins[i]);
  free(s->origins);
  free_paths(s->includes, s->nincludes);
  free(s->file);
  free(s);
}

const SpecNode *spec_root(const Spec *s) { return s ? s->root : NULL; }

const char *spec_file(const Spec *s) { return s ? s->file : NULL; }

/* ---- lookups ------------------------------------------------------------------------------ */

const SpecNode *spec_get(const SpecNode *map, const char *key) {
  if (!map || map->kind != SPEC_MAP || !key)
    return NULL;
  for (int i = 0; i < map->n; i++)
    if (strcmp(map->keys[i]->text, key) == 0)
      return map->items[i];
  return NULL;
}

/* Index of the key equal to the len bytes at `name`, or -1. */
static int map_find_n(const SpecNode *map, const char *name, size_t len) {
  for (int i = 0; i < map->n; i++)
    if (strlen(map->keys[i]->text) == len && memcmp(map->keys[i]->text, name, len) == 0)
      return i;
  return -1;
}

/* Appends to buf the path from `node` down to `target` ("model.materials[0]"); 1 if found. */
static int path_to(const SpecNode *node, const SpecNode *target, char *buf, size_t size,
                   size_t len) {
  if (node == target) {
    buf[len < size ? len : size - 1] = '\0';
    return 1;
  }
  if (node->kind == SPEC_SCALAR)
    return 0;
  for (int i = 0; i < node->n; i++) {
    int k = node->kind == SPEC_MAP
                ? snprintf(buf + len, size - len, "%s%s", len ? "." : "", node->keys[i]->text)
                : snprintf(buf + len, size - len, "[%d]", i);
    size_t next = k < 0 ? len : len + (size_t)k;
    if (next >= size)
      next = size - 1;
    if (path_to(node->items[i], target, buf, size, next))
      return 1;
  }
  return 0;
}

/* "in model.materials[0]", "at the top level" or "in this map". */
static const char *where_is(const Spec *s, const SpecNode *map, char *buf, size_t size) {
  char path[256];
  if (s && s->root == map)
    snprintf(buf, size, "at the top level");
  else if (s && s->root && path_to(s->root, map, path, sizeof path, 0))
    snprintf(buf, size, "in %s", path);
  else
    snprintf(buf, size, "in this map");
  return buf;
}

/* The value of `key`: 0 and *val set, 1 absent and optional, -1 error. */
static int lookup(const Spec *s, const SpecNode *map, const char *key, int required,
                  const SpecNode **val, SpecError *err) {
  char what[320];
  *val = NULL;
  if (!key)
    return spec_fail(err, s, map, "internal error: value looked up without a key name");
  if (!map)
    return required ? spec_fail(err, s, NULL, "missing required key '%s'", key) : 1;
  if (map->kind != SPEC_MAP)
    return spec_fail(err, s, map, "expected a map holding '%s', got %s", key,
                     describe(map, what, sizeof what));
  *val = spec_get(map, key);
  if (*val)
    return 0;
  if (!required)
    return 1;
  return spec_fail(err, s, map, "missing required key '%s' %s", key,
                   where_is(s, map, what, sizeof what));
}

int spec_check_keys(const Spec *s, const SpecNode *map, const char *where,
                    const char *const *allowed, SpecError *err) {
  char what[64], hint[SPEC_QUOTE_MAX + 32], list[400], text[SPEC_QUOTE_MAX + 4];
  if (!map)
    return 0;
  if (!where)
    where = "this map";
  if (map->kind != SPEC_MAP)
    return spec_fail(err, s, map, "expected a map for %s, got %s", where,
                     describe(map, what, sizeof what));
  for (int i = 0; i < map->n; i++) {
    const char *key = map->keys[i]->text;
    Nearest near;
    int ok = 0;
    nearest_init(&near, key);
    for (int j = 0; allowed && allowed[j] && !ok; j++) {
      ok = strcmp(key, allowed[j]) == 0;
      nearest_try(&near, allowed[j]);
    }
    if (ok)
      continue;
    if (near.best)
      return spec_fail(err, s, map->keys[i], "unknown key '%s' in %s%s",
                       abbrev(key, text, sizeof text), where,
                       nearest_hint(&near, hint, sizeof hint));
    if (!allowed || !allowed[0])
      return spec_fail(err, s, map->keys[i], "unknown key '%s' in %s (no keys are allowed)",
                       abbrev(key, text, sizeof text), where);
    return spec_fail(err, s, map->keys[i], "unknown key '%s' in %s (valid keys: %s)",
                     abbrev(key, text, sizeof text), where,
                     choice_list(allowed, ", ", list, sizeof list));
  }
  return 0;
}

/* ---- typed getters ------------------------------------------------------------------------ */

/* inf, infinity, nan with an optional sign and YAML's optional leading dot (.inf, -.NaN). */
static int is_nonfinite_word(const char *text) {
  if (*text == '+' || *text == '-')
    text++;
  if (*text == '.')
    text++;
  return strcasecmp(text, "inf") == 0 || strcasecmp(text, "infinity") == 0 ||
         strcasecmp(text, "nan") == 0;
}

int spec_node_number(const Spec *s, const SpecNode *node, double *out, SpecError *err) {
  char what[SPEC_QUOTE_MAX + 32], text[SPEC_QUOTE_MAX + 4];
  char *end;
  if (!node || node->kind != SPEC_SCALAR || node->quoted || !node->text[0])
    return spec_fail(err, s, node, "expected a number, got %s", describe(node, what, sizeof what));
  if (is_nonfinite_word(node->text))
    return spec_fail(err, s, node, "'%s' is not a finite number",
                     abbrev(node->text, text, sizeof text));
  double v;
  if (number_parse(node->text, &v)) {
    const double c_lib = strtod(node->text, &end); /* a form the C library reads (0x5, nan(1)) */
    if (end != node->text && *end == '\0' && !isfinite(c_lib))
      return spec_fail(err, s, node, "'%s' is not a finite number", abbrev(node->text, text, sizeof text));
    if (end != node->text && *end == '\0')
      return spec_fail(err, s, node, "'%s' is not a decimal number (numbers are written like 12, -0.5 or 2.1e5)",
                       abbrev(node->text, text, sizeof text));
    return spec_fail(err, s, node, "expected a number, got %s", describe(node, what, sizeof what));
  }
  if (!isfinite(v))
    return spec_fail(err, s, node, "'%s' is not a finite number",
                     abbrev(node->text, text, sizeof text));
  *out = v;
  return 0;
}

int spec_number(const Spec *s, const SpecNode *map, const char *key, int required,
                double *out, SpecError *err) {
  const SpecNode *val;
  double v;
  int rc = lookup(s, map, key, required, &val, err);
  if (rc)
    return rc;
  if (spec_node_number(s, val, &v, err))
    return -1;
  *out = v;
  return 0;
}

int spec_int(const Spec *s, const SpecNode *map, const char *key, int required, int *out,
             SpecError *err) {
  const SpecNode *val;
  char text[SPEC_QUOTE_MAX + 4];
  double v;
  int rc = lookup(s, map, key, required, &val, err);
  if (rc)
    return rc;
  if (spec_node_number(s, val, &v, err))
    return -1;
  if (v != floor(v))
    return spec_fail(err, s, val, "expected a whole number, got '%s'",
                     abbrev(val->text, text, sizeof text));
  if (v < INT_MIN || v > INT_MAX)
    return spec_fail(err, s, val, "'%s' is out of range for a whole number (%d to %d)",
                     abbrev(val->text, text, sizeof text), INT_MIN, INT_MAX);
  *out = (int)v;
  return 0;
}

int spec_bool(const Spec *s, const SpecNode *map, const char *key, int required, int *out,
              SpecError *err) {
  static const char *const yes[] = {"true", "yes", "on"}, *const no[] = {"false", "no", "off"};
  const SpecNode *val;
  char what[SPEC_QUOTE_MAX + 32];
  int rc = lookup(s, map, key, required, &val, err);
  if (rc)
    return rc;
  if (val->kind == SPEC_SCALAR && !val->quoted) {
    for (int i = 0; i < 3; i++) {
      if (strcasecmp(val->text, yes[i]) == 0 || strcasecmp(val->text, no[i]) == 0) {
        *out = strcasecmp(val->text, yes[i]) == 0;
        return 0;
      }
    }
  }
  return spec_fail(err, s, val, "expected true or false (or yes/no, on/off) for %s, got %s", key,
                   describe(val, what, sizeof what));
}

int spec_string(const Spec *s, const SpecNode *map, const char *key, int required,
                const char **out, SpecError *err) {
  const SpecNode *val;
  char what[SPEC_QUOTE_MAX + 32];
  int rc = lookup(s, map, key, required, &val, err);
  if (rc)
    return rc;
  /* An unquoted empty value is YAML's null: write '' for an empty text on purpose. */
  if (val->kind != SPEC_SCALAR || (!val->quoted && !val->text[0]))
    return spec_fail(err, s, val, "expected a text value for %s, got %s", key,
                     describe(val, what, sizeof what));
  *out = val->text;
  return 0;
}

/* " [x, y, z]" for points, "" otherwise. */
static const char *vector_shape(int n) { return n == 3 ? " [x, y, z]" : ""; }

int spec_vector(const Spec *s, const SpecNode *map, const char *key, int required, int n,
                double *out, SpecError *err) {
  const SpecNode *val;
  char what[SPEC_QUOTE_MAX + 32];
  double v;
  int rc = lookup(s, map, key, required, &val, err);
  if (rc)
    return rc;
  if (n < 1)
    return spec_fail(err, s, val, "cannot read %s: asked for %d numbers", key, n);
  if (val->kind != SPEC_SEQ)
    return spec_fail(err, s, val, "expected a sequence of %d number%s%s, got %s", n,
                     n == 1 ? "" : "s", vector_shape(n), describe(val, what, sizeof what));
  if (val->n != n)
    return spec_fail(err, s, val, "expected %d number%s%s, got %d", n, n == 1 ? "" : "s",
                     vector_shape(n), val->n);
  for (int i = 0; i < n; i++) /* check all before writing any */
    if (spec_node_number(s, val->items[i], &v, err))
      return -1;
  for (int i = 0; i < n; i++)
    spec_node_number(s, val->items[i], &out[i], err);
  return 0;
}

int spec_enum(const Spec *s, const SpecNode *map, const char *key, int required,
              const char *const *choices, int *out, SpecError *err) {
  const SpecNode *val;
  char what[SPEC_QUOTE_MAX + 32], list[400], hint[SPEC_QUOTE_MAX + 32];
  char text[SPEC_QUOTE_MAX + 4];
  Nearest near;
  int rc = lookup(s, map, key, required, &val, err);
  if (rc)
    return rc;
  if (!choices || !choices[0])
    return spec_fail(err, s, val, "internal error: no valid values given for %s", key);
  choice_list(choices, " or ", list, sizeof list);
  if (val->kind != SPEC_SCALAR)
    return spec_fail(err, s, val, "expected one of %s for %s, got %s", list, key,
                     describe(val, what, sizeof what));
  nearest_init(&near, val->text);
  for (int i = 0; choices[i]; i++) {
    if (strcmp(val->text, choices[i]) == 0) {
      *out = i;
      return 0;
    }
    nearest_try(&near, choices[i]);
  }
  if (near.best)
    return spec_fail(err, s, val, "'%s' is not a valid %s (expected %s), did you mean '%s'?",
                     abbrev(val->text, text, sizeof text), key, list,
                     abbrev(near.best, hint, sizeof hint));
  return spec_fail(err, s, val, "'%s' is not a valid %s (expected %s)",
                   abbrev(val->text, text, sizeof text), key, list);
}

/* ---- --set overrides ---------------------------------------------------------------------- */

/* Where an assignment lands: replace parent's item `index`, or add key `name` to a map. */
typedef struct {
  SpecNode *parent;
  int index;        /* -1: a new key */
  const char *name; /* the last path component (not NUL-terminated) */
  size_t len;
} SetTarget;

/* " in model.beams" or " at the top level" for the first `len` bytes of the path. */
static const char *set_where(const char *path, size_t len, char *buf, size_t size) {
  if (len == 0)
    snprintf(buf, size, "at the top level");
  else
    snprintf(buf, size, "in %.*s", (int)len, path);
  return buf;
}

/* The item of a sequence named by a 0-based index or by its `name` value; -1 with err. */
static int set_seq_item(const char *asg, const SpecNode *seq, const char *comp, size_t len,
                        size_t prefix, SpecError *err) {
  char where[300], hint[SPEC_QUOTE_MAX + 32];
  size_t digits = strspn(comp, "0123456789");
  if (digits >= len) {
    long index = len > 9 ? LONG_MAX : strtol(comp, NULL, 10);
    if (index >= seq->n)
      return fail_at(err, "", asg, 0, 0, "index %.*s is out of range %s (it has %d item%s)",
                     (int)len, comp, set_where(asg, prefix, where, sizeof where), seq->n,
                     seq->n == 1 ? "" : "s");
    return (int)index;
  }
  char *name = dup_n(comp, len);
  Nearest near;
  if (!name)
    return fail_at(err, "", asg, 0, 0, "out of memory");
  nearest_init(&near, name);
  for (int i = 0; i < seq->n; i++) {
    const SpecNode *item_name = spec_get(seq->items[i], "name");
    if (item_name && item_name->kind == SPEC_SCALAR) {
      if (strcmp(item_name->text, name) == 0) {
        free(name);
        return i;
      }
      nearest_try(&near, item_name->text);
    }
  }
  fail_at(err, "", asg, 0, 0, "no item named '%s' %s%s", name,
          set_where(asg, prefix, where, sizeof where), nearest_hint(&near, hint, sizeof hint));
  free(name);
  return -1;
}

/* "no key 'bems' in model (did you mean 'beams'?)" */
static int set_no_key(const char *asg, const SpecNode *map, const char *comp, size_t len,
                      size_t prefix, SpecError *err) {
  char where[300], hint[SPEC_QUOTE_MAX + 32];
  char *name = dup_n(comp, len);
  Nearest near;
  if (!name)
    return fail_at(err, "", asg, 0, 0, "out of memory");
  nearest_init(&near, name);
  for (int i = 0; i < map->n; i++)
    nearest_try(&near, map->keys[i]->text);
  fail_at(err, "", asg, 0, 0, "no key '%s' %s%s", name,
          set_where(asg, prefix, where, sizeof where), nearest_hint(&near, hint, sizeof hint));
  free(name);
  return -1;
}

/* Walks the path (the bytes of `asg` before '=') to the slot the value goes in. */
static int set_resolve(const Spec *s, const char *asg, size_t path_len, SetTarget *t,
                       SpecError *err) {
  SpecNode *cur = s->root;
  size_t pos = 0;
  for (;;) {
    const char *comp = asg + pos;
    const char *dot = memchr(comp, '.', path_len - pos);
    size_t len = dot ? (size_t)(dot - comp) : path_len - pos;
    size_t prefix = pos ? pos - 1 : 0; /* the path up to this component, without the dot */
    int last = !dot, index;
    if (len == 0)
      return fail_at(err, "", asg, 0, 0, "empty component in path '%.*s'", (int)path_len, asg);
    if (cur->kind == SPEC_MAP) {
      index = map_find_n(cur, comp, len);
      if (index < 0 && !last)
        return set_no_key(asg, cur, comp, len, prefix, err);
    } else if (cur->kind == SPEC_SEQ) {
      index = set_seq_item(asg, cur, comp, len, prefix, err);
      if (index < 0)
        return -1;
    } else {
      return fail_at(err, "", asg, 0, 0, "cannot go into '%.*s': %.*s is a single value",
                     (int)len, comp, (int)prefix, asg);
    }
    if (last) {
      t->parent = cur;
      t->index = index;
      t->name = comp;
      t->len = len;
      return 0;
    }
    cur = cur->items[index];
    pos += len + 1;
  }
}

/* Parses the value text as YAML into a tree whose nodes all carry `origin` and line:col. */
static int set_value(const Spec *s, const char *origin, const char *value, int line, int col,
                     SpecNode **out, SpecError *err) {
  Conv c = {s->file, origin, line, col, value, strlen(value), err, NULL, NULL, NULL, 0};
  if (conv_parse(&c, out))
    return -1;
  if (!*out) { /* "key=" with nothing after: an empty value, like "key:" in the file */
    yaml_mark_t none = {0, 0, 0};
    *out = conv_new(&c, SPEC_SCALAR, &none);
    if (*out)
      (*out)->text = dup_str("");
    if (!*out || !(*out)->text) {
      node_free(*out);
      *out = NULL;
      return fail_at(err, "", origin, 0, 0, "out of memory");
    }
  }
  return 0;
}

int spec_set(Spec *s, const char *assignment, SpecError *err) {
  if (!s || !assignment)
    return fail_at(err, "(rig file)", NULL, 0, 0, "--set: nothing to set");
  const char *eq = strchr(assignment, '=');
  SetTarget t = {NULL, -1, NULL, 0};
  if (!eq)
    return fail_at(err, "", assignment, 0, 0, "expected PATH=VALUE (no '=' found)");
  if (eq == assignment)
    return fail_at(err, "", assignment, 0, 0, "empty path before '='");
  if (set_resolve(s, assignment, (size_t)(eq - assignment), &t, err))
    return -1;

  /* Everything that can fail happens before the tree changes. */
  const SpecNode *at = t.index >= 0 ? t.parent->items[t.index] : t.parent;
  char *origin = dup_str(assignment);
  char **origins = origin ? realloc(s->origins, (size_t)(s->norigins + 1) * sizeof *origins)
                          : NULL;
  SpecNode *value = NULL, *key = NULL;
  if (origins)
    s->origins = origins;
  if (!origins) {
    free(origin);
    return fail_at(err, "", assignment, 0, 0, "out of memory");
  }
  if (set_value(s, origin, eq + 1, at->line, at->col, &value, err)) {
    free(origin);
    return -1;
  }
  if (t.index < 0) {
    SpecNode **keys = realloc(t.parent->keys, (size_t)(t.parent->n + 1) * sizeof *keys);
    if (keys)
      t.parent->keys = keys;
    SpecNode **items = keys ? realloc(t.parent->items, (size_t)(t.parent->n + 1) * sizeof *items)
                            : NULL;
    if (items)
      t.parent->items = items;
    key = items ? calloc(1, sizeof *key) : NULL;
    if (key)
      key->text = dup_n(t.name, t.len);
    if (!key || !key->text) {
      free(key);
      node_free(value);
      free(origin);
      return fail_at(err, "", assignment, 0, 0, "out of memory");
    }
    key->kind = SPEC_SCALAR;
    key->origin = origin;
    key->line = at->line;
    key->col = at->col;
    t.parent->keys[t.parent->n] = key;
    t.parent->items[t.parent->n] = value;
    t.parent->n++;
  } else {
    node_free(t.parent->items[t.index]);
    t.parent->items[t.index] = value;
  }
  s->origins[s->norigins++] = origin;
  return 0;
}

/* Gives the nodes that override `origin` made the position of the `set:` item that made them,
 * so their errors point into the rig file like any other value. */
static void retag(SpecNode *node, const char *origin, const SpecNode *item) {
  if (!node) return;
  if (node->origin == origin) {
    node->origin = NULL;
    node->file = item->file;
    node->line = item->line;
    node->col = item->col;
  }
  for (int i = 0; i < node->n; i++) {
    if (node->kind == SPEC_MAP) retag(node->keys[i], origin, item);
    retag(node->items[i], origin, item);
  }
}

int spec_apply_sets(Spec *s, const char *key, SpecError *err) {
  const SpecNode *list = spec_get(s->root, key);
  if (!list) return 0;
  if (list->kind != SPEC_SEQ)
    return spec_fail(err, s, list, "expected a list of \"path=value\" strings for '%s'", key);
  const size_t klen = strlen(key);
  for (int i = 0; i < list->n; i++) { /* check all first: applying one may not touch the list */
    const SpecNode *item = list->items[i];
    if (item->kind != SPEC_SCALAR) return spec_fail(err, s, item, "expected a \"path=value\" string");
    if (strncmp(item->text, key, klen) == 0 && (item->text[klen] == '.' || item->text[klen] == '='))
      return spec_fail(err, s, item, "'%s' cannot override itself", key);
  }
  for (int i = 0; i < list->n; i++) {
    const SpecNode *item = list->items[i];
    SpecError inner;
    if (spec_set(s, item->text, &inner)) {
      /* the message starts "--set TEXT: "; say where the entry is instead */
      const size_t prefix = strlen("--set ") + strlen(item->text) + 2;
      const char *msg = strncmp(inner.msg, "--set ", 6) == 0 && strlen(inner.msg) >= prefix ? inner.msg + prefix : inner.msg;
      return spec_fail(err, s, item, "set '%s': %s", item->text, msg);
    }
    retag(s->root, s->origins[s->norigins - 1], item);
  }
  return 0;
}
