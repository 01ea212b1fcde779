/* read.h (report): reading the files of a run or study directory for its report: JSON
 * (jansson, through the bounded reader of util/file.h), sorted file lists, and the getters
 * that give "" or NaN for what a file does not have (a report shows a gap, it does not fail). */
#ifndef CTBARIG_REPORT_READ_H
#define CTBARIG_REPORT_READ_H

#include <stddef.h>

#include <jansson.h>

/* DIR/NAME parsed: a new reference, or NULL with err "DIR/NAME: what is wrong". */
json_t *report_read_json(const char *dir, const char *name, char *err, size_t errlen);
/* The string member `key` of o, or "" (absent, not a string). */
const char *report_jstr(json_t *o, const char *key);
/* The number member `key` of o, or NaN. */
double report_jnum(json_t *o, const char *key);
/* 1 if DIR/NAME exists. */
int report_exists(const char *dir, const char *name);
/* The names in directory `dir` that start with `prefix` (NULL: any) and end with `suffix`,
 * sorted by strcmp (the same order everywhere): their number (0 if none or no directory),
 * *names malloc'd; free with report_list_free. */
int report_list(const char *dir, const char *prefix, const char *suffix, char ***names);
void report_list_free(char **names, int n);

/* A CSV file as text cells (libcsv: quoted fields, embedded commas): row 0 is the header. */
typedef struct {
  int nrow;
  int *ncell;      /* cells of each row */
  char ***cell;    /* cell[row][i], NUL-terminated */
} ReportCsv;
/* DIR/NAME read: 0, or -1 with err "DIR/NAME: what is wrong". */
int report_read_csv(const char *dir, const char *name, ReportCsv *t, char *err, size_t errlen);
void report_csv_free(ReportCsv *t);
/* The column of the header named `name`, or -1. */
int report_csv_column(const ReportCsv *t, const char *name);
/* Cell (row, col), or "" when the row is short. */
const char *report_csv_cell(const ReportCsv *t, int row, int col);

#endif
