/* number.h: the one syntax of numbers in rig files, CSV tables and the command line.
 *
 * Decimal only: [+-] digits [. digits] [e|E [+-] digits], with at least one digit before or
 * after the point (5, -0.25, .5, 5., 2.1e5). Hexadecimal (0x5, 0x1p3), inf, nan and the other
 * forms strtod also takes are refused, as is anything after the number. */
#ifndef CTBARIG_UTIL_NUMBER_H
#define CTBARIG_UTIL_NUMBER_H

#include <stddef.h>

/* Parses the decimal number at the start of s into *v; returns the number of bytes it took,
 * or 0 when s does not start with one. A value that overflows to infinity is taken (the
 * caller refuses non-finite values with its own message). */
size_t number_scan(const char *s, double *v);

/* The whole of s is one decimal number: 0 and *v set, or -1. */
int number_parse(const char *s, double *v);

/* A comparison tolerance: a finite decimal number > 0, absolute ("0.02") or a percentage
 * ("3%", *value then the fraction 0.03 and *relative 1). 0, or -1. */
int number_parse_tolerance(const char *s, double *value, int *relative);

#endif
