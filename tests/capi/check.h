/* Checks shared by the C tests of the ABI: each failed check prints where and
   why, and main returns the count. */
#ifndef LABECOP_TESTS_CAPI_CHECK_H
#define LABECOP_TESTS_CAPI_CHECK_H

#include <stdio.h>
#include <string.h>

#include "labecop/labecop.h"

static int failures = 0;

#define CHECK(cond)                                                            \
  do {                                                                         \
    if (!(cond)) {                                                             \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      ++failures;                                                              \
    }                                                                          \
  } while (0)

#define CHECK_OK(call)                                                          \
  do {                                                                          \
    const int status_ = (call);                                                 \
    if (status_ != LBC_OK) {                                                    \
      fprintf(stderr, "%s:%d: %s returned %s: %s\n", __FILE__, __LINE__, #call, \
              lbc_status_name(status_), lbc_last_error()->message);             \
      ++failures;                                                               \
    }                                                                           \
  } while (0)

/* The call fails with status `want` and exactly the message `text`. */
#define CHECK_FAILS_WITH(call, want, text)                                                        \
  do {                                                                                            \
    lbc_clear_error();                                                                            \
    const int status_ = (call);                                                                   \
    if (status_ != (want) || strcmp(lbc_last_error()->message, (text)) != 0) {                    \
      fprintf(stderr, "%s:%d: %s returned %s \"%s\"\n  expected %s \"%s\"\n", __FILE__, __LINE__, \
              #call, lbc_status_name(status_), lbc_last_error()->message, lbc_status_name(want),  \
              (text));                                                                            \
      ++failures;                                                                                 \
    }                                                                                             \
  } while (0)

#endif
