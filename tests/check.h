/* check.h: the tiny assertion layer every ctbarig test uses.
 * A test file is a main() that calls CHECK* macros; any failure prints FILE:LINE and the
 * values, and the process exits non-zero at the end (ctest reads the exit code). */
#ifndef CTBARIG_TESTS_CHECK_H
#define CTBARIG_TESTS_CHECK_H
#include <math.h>
#include <stdio.h>
#include <string.h>

static int check_failures;
static int check_count;

#define CHECK(cond)                                                                  \
  do {                                                                               \
    check_count++;                                                                   \
    if (!(cond)) {                                                                   \
      check_failures++;                                                              \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond);     \
    }                                                                                \
  } while (0)

/* |got - want| <= tol (absolute). */
#define CHECK_NEAR(got, want, tol)                                                   \
  do {                                                                               \
    double g_ = (got), w_ = (want), t_ = (tol);                                      \
    check_count++;                                                                   \
    if (!(fabs(g_ - w_) <= t_)) {                                                    \
      check_failures++;                                                              \
      fprintf(stderr, "%s:%d: %s = %.10g, want %.10g +- %.3g (off by %.3g)\n",      \
              __FILE__, __LINE__, #got, g_, w_, t_, g_ - w_);                        \
    }                                                                                \
  } while (0)

/* |got/want - 1| <= rel. */
#define CHECK_REL(got, want, rel)                                                    \
  do {                                                                               \
    double g_ = (got), w_ = (want), r_ = (rel);                                      \
    check_count++;                                                                   \
    if (!(fabs(g_ - w_) <= r_ * fabs(w_))) {                                         \
      check_failures++;                                                              \
      fprintf(stderr, "%s:%d: %s = %.10g, want %.10g within %.3g%% (off by %.4f%%)\n", \
              __FILE__, __LINE__, #got, g_, w_, 100.0 * r_,                          \
              100.0 * (g_ - w_) / w_);                                               \
    }                                                                                \
  } while (0)

#define CHECK_STR_CONTAINS(hay, needle)                                              \
  do {                                                                               \
    const char *h_ = (hay), *n_ = (needle);                                          \
    check_count++;                                                                   \
    if (!h_ || !strstr(h_, n_)) {                                                    \
      check_failures++;                                                              \
      fprintf(stderr, "%s:%d: \"%s\" does not contain \"%s\"\n", __FILE__, __LINE__, \
              h_ ? h_ : "(null)", n_);                                               \
    }                                                                                \
  } while (0)

static inline int check_report(const char *name) {
  if (check_failures)
    fprintf(stderr, "%s: %d of %d checks failed\n", name, check_failures, check_count);
  else
    printf("%s: all %d checks passed\n", name, check_count);
  return check_failures ? 1 : 0;
}

#endif
