/* units.c: parsing units as other tools write them and converting between compatible ones
 * (see units.h). */
#include "util/units.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The symbols, each in SI and its powers of kg, m, s, rad. */
static const struct {
  const char *symbol;
  double factor;
  int dim[4];
} SYMBOLS[] = {
    {"m", 1.0, {0, 1, 0, 0}},      {"mm", 1e-3, {0, 1, 0, 0}},    {"cm", 1e-2, {0, 1, 0, 0}},
    {"km", 1e3, {0, 1, 0, 0}},     {"um", 1e-6, {0, 1, 0, 0}},    {"\xc2\xb5m", 1e-6, {0, 1, 0, 0}},
    {"in", 0.0254, {0, 1, 0, 0}},  {"kg", 1.0, {1, 0, 0, 0}},     {"g", 1e-3, {1, 0, 0, 0}},
    {"t", 1e3, {1, 0, 0, 0}},      {"s", 1.0, {0, 0, 1, 0}},      {"ms", 1e-3, {0, 0, 1, 0}},
    {"min", 60.0, {0, 0, 1, 0}},   {"h", 3600.0, {0, 0, 1, 0}},   {"Hz", 1.0, {0, 0, -1, 0}},
    {"N", 1.0, {1, 1, -2, 0}},     {"kN", 1e3, {1, 1, -2, 0}},    {"mN", 1e-3, {1, 1, -2, 0}},
    {"MN", 1e6, {1, 1, -2, 0}},    {"lbf", 4.4482216152605, {1, 1, -2, 0}},
    {"Nm", 1.0, {1, 2, -2, 0}},    {"Nmm", 1e-3, {1, 2, -2, 0}},  {"kNm", 1e3, {1, 2, -2, 0}},
    {"kNmm", 1.0, {1, 2, -2, 0}},  {"J", 1.0, {1, 2, -2, 0}},
    {"Pa", 1.0, {1, -1, -2, 0}},   {"kPa", 1e3, {1, -1, -2, 0}},  {"MPa", 1e6, {1, -1, -2, 0}},
    {"GPa", 1e9, {1, -1, -2, 0}},  {"bar", 1e5, {1, -1, -2, 0}},
    {"rad", 1.0, {0, 0, 0, 1}},    {"mrad", 1e-3, {0, 0, 0, 1}},  {"deg", M_PI / 180, {0, 0, 0, 1}},
    {"\xc2\xb0", M_PI / 180, {0, 0, 0, 1}}, {"degree", M_PI / 180, {0, 0, 0, 1}},
    {"degrees", M_PI / 180, {0, 0, 0, 1}},  {"rev", 2 * M_PI, {0, 0, 0, 1}},
    {"-", 1.0, {0, 0, 0, 0}},      {"1", 1.0, {0, 0, 0, 0}},      {"%", 0.01, {0, 0, 0, 0}},
};

/* The largest power of a symbol (m^9): no unit has more, and the sums of powers cannot overflow. */
#define POWER_MAX 9

/* One symbol with its power, e.g. "mm^2", "s-1", "mm²": 0, or -1. */
static int factor_of(const char *tok, int sign, Unit *u) {
  char sym[32];
  size_t n = strcspn(tok, "^");
  int power = 1;
  if (tok[n] == '^') {
    char *end;
    const long p = strtol(tok + n + 1, &end, 10);
    if (end == tok + n + 1 || *end || p == 0 || p < -POWER_MAX || p > POWER_MAX) return -1;
    power = (int)p;
  } else if (n >= 2 && !strcmp(tok + n - 2, "\xc2\xb2")) n -= 2, power = 2; /* ² */
  else if (n >= 2 && !strcmp(tok + n - 2, "\xc2\xb3")) n -= 2, power = 3;   /* ³ */
  else {
    size_t k = n;
    while (k > 0 && (isdigit((unsigned char)tok[k - 1]) || tok[k - 1] == '-')) k--;
    if (k > 0 && k < n && strcmp(tok, "1") != 0) { /* mm2, s-1 */
      char *end;
      const long p = strtol(tok + k, &end, 10);
      if (*end || p == 0 || p < -POWER_MAX || p > POWER_MAX) return -1;
      power = (int)p;
      n = k;
    }
  }
  if (n == 0 || n >= sizeof sym) return -1;
  memcpy(sym, tok, n);
  sym[n] = '\0';
  for (size_t i = 0; i < sizeof SYMBOLS / sizeof SYMBOLS[0]; i++)
    if (!strcmp(SYMBOLS[i].symbol, sym)) {
      u->factor *= pow(SYMBOLS[i].factor, sign * power);
      for (int d = 0; d < 4; d++) u->dim[d] += sign * power * SYMBOLS[i].dim[d];
      return 0;
    }
  return -1;
}

int unit_parse(const char *text, Unit *u) {
  char buf[128];
  memset(u, 0, sizeof *u);
  u->factor = 1.0;
  if (strlen(text) >= sizeof buf) return -1;
  /* separators of a product: space, '*', '.', '·' (U+00B7), '⋅' (U+22C5), and '-' between two
   * letters (N-mm); '/' starts the denominator */
  size_t n = 0;
  for (const char *p = text; *p; p++) {
    if (!strncmp(p, "\xc2\xb7", 2)) buf[n++] = ' ', p += 1;
    else if (!strncmp(p, "\xe2\x8b\x85", 3)) buf[n++] = ' ', p += 2;
    else if (*p == '*' || *p == '.') buf[n++] = ' ';
    else if (*p == '-' && p > text && isalpha((unsigned char)p[-1]) && isalpha((unsigned char)p[1])) buf[n++] = ' ';
    else if (*p == '/') buf[n++] = ' ', buf[n++] = '/', buf[n++] = ' ';
    else buf[n++] = *p;
    if (n + 4 >= sizeof buf) return -1;
  }
  buf[n] = '\0';
  int sign = 1, per = 0; /* per: a '/' waits for its unit */
  for (char *save = NULL, *tok = strtok_r(buf, " \t", &save); tok; tok = strtok_r(NULL, " \t", &save)) {
    if (!strcmp(tok, "/")) {
      if (per) return -1;
      sign = -1, per = 1;
      continue;
    }
    if (factor_of(tok, sign, u)) return -1;
    per = 0;
  }
  return per ? -1 : 0; /* "" is dimensionless; "N/" is not a unit */
}

int unit_conversion(const char *from, const char *to, double *scale) {
  Unit a, b;
  if (unit_parse(from, &a) || unit_parse(to, &b)) return -1;
  for (int d = 0; d < 4; d++)
    if (a.dim[d] != b.dim[d]) return -1;
  *scale = a.factor / b.factor;
  return 0;
}
