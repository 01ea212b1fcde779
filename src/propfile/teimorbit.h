/* teimorbit.h: the TeimOrbit text format of Adams/Car property files (.bus, .spr, .dpr, .bum),
 * read into blocks of entries and tables with their positions.
 *
 * A file is a sequence of lines:
 *   [NAME]            starts a block (MDI_HEADER, UNITS, SPRING_DATA, CURVE, FX_CURVE, ...)
 *   (NAME)            starts a sub-block inside the block (COMMENTS, ...): it names the tables
 *                     that follow it
 *   KEY = VALUE       an entry: a decimal number or a 'quoted text'
 *   {a b c}           a table's column names; the lines after it are its rows
 *   1.5  -200.0       a row of a table: numbers (a block may hold a table without a {header})
 *   'text'            a row of a text table, such as the comment lines under {comment_string}
 *   $ ... or ! ...    a comment, to the end of the line (outside quotes)
 * Anything else is refused with "FILE:LINE:COL: what is wrong". Nothing here knows what a
 * bushing is: src/propfile/adams.c gives the blocks their meaning. */
#ifndef CTBARIG_PROPFILE_TEIMORBIT_H
#define CTBARIG_PROPFILE_TEIMORBIT_H

#include <stddef.h>

#define TEIM_NAME 48
#define TEIM_TEXT 160
#define TEIM_MAX_COLS 8

typedef struct {
  char key[TEIM_NAME];   /* upper case */
  int line, col;         /* 1-based, of the key */
  int value_col;         /* of the value */
  int is_text;           /* 'quoted' */
  double number;
  char text[TEIM_TEXT];
} TeimEntry;

typedef struct {
  char sub[TEIM_NAME];   /* the (SUB-BLOCK) it follows, upper case, or "" */
  int line, col;         /* of its {header}, or of its first row */
  int text;              /* a table of 'quoted' lines (comments): only nrow is kept */
  int ncol;
  char name[TEIM_MAX_COLS][TEIM_NAME]; /* the columns' names from the header, lower case;
                                        * "" without a header */
  int nrow;
  double *v;             /* nrow * ncol, row-major, in the file's units */
  int *row_line;         /* nrow: the line of each row */
} TeimTable;

typedef struct {
  char name[TEIM_NAME];  /* upper case, without brackets */
  int line, col;
  int nentry;
  TeimEntry *entry;
  int ntable;
  TeimTable *table;
} TeimBlock;

typedef struct {
  char *file;            /* FILE in messages */
  int nblock;
  TeimBlock *block;
} TeimFile;

/* Reads `path` (a regular file of at most 4 MiB) into f. 0, or -1 with err
 * "FILE:LINE:COL: what is wrong" and f empty. */
int teim_read(const char *path, TeimFile *f, char *err, size_t errlen);
/* The same from memory; `name` is FILE in messages. */
int teim_parse(const char *name, const char *text, size_t len, TeimFile *f, char *err, size_t errlen);
void teim_free(TeimFile *f);

/* The first block of that name (case-insensitive), or NULL. */
const TeimBlock *teim_block(const TeimFile *f, const char *name);
/* The entry of that key in the block (case-insensitive), or NULL. */
const TeimEntry *teim_entry(const TeimBlock *b, const char *key);

#endif
