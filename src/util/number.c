/* number.c: decimal numbers only (see number.h); strtod converts once the syntax is checked. */
#include "util/number.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static size_t digits(const char *s) {
  size_t n = 0;
  while (isdigit((unsigned char)s[n])) n++;
  return n;
}

size_t number_scan(const char *s, double *v) {
  size_t i = (s[0] == '+' || s[0] == '-') ? 1 : 0;
  const size_t whole = digits(s + i);
  i += whole;
  size_t frac = 0;
  if (s[i] == '.') {
    frac = digits(s + i + 1);
    if (whole == 0 && frac == 0) return 0;
    i += 1 + frac;
  }
  if (whole == 0 && frac == 0) return 0;
  if (s[i] == 'e' || s[i] == 'E') {
    size_t j = i + 1;
    if (s[j] == '+' || s[j] == '-') j++;
    const size_t e = digits(s + j);
    if (e > 0) i = j + e; /* "5e" is 5 followed by "e": the caller sees the rest */
  }
  /* strtod on exactly those bytes (on the whole string it would read on into "0x5"). */
  char small[64], *copy = i < sizeof small ? small : malloc(i + 1);
  if (!copy) return 0;
  memcpy(copy, s, i);
  copy[i] = '\0';
  *v = strtod(copy, NULL);
  if (copy != small) free(copy);
  return i;
}

int number_parse(const char *s, double *v) {
  double x;
  const size_t n = number_scan(s, &x);
  if (n == 0 || s[n] != '\0') return -1;
  *v = x;
  return 0;
}

int number_parse_tolerance(const char *s, double *value, int *relative) {
  double v;
  const size_t n = number_scan(s, &v);
  const int pct = n > 0 && s[n] == '%';
  if (n == 0 || s[n + (size_t)pct] != '\0' || !isfinite(v) || !(v > 0.0)) return -1;
  *relative = pct;
  *value = pct ? v / 100.0 : v;
  return 0;
}
