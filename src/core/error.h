/* Internal helpers for filling rb_error (the library never prints). */
#ifndef RB_CORE_ERROR_H
#define RB_CORE_ERROR_H

#include "rotbeam.h"

#if defined(__GNUC__)
#define RB_PRINTF_LIKE(f, a) __attribute__((format(printf, f, a)))
#else
#define RB_PRINTF_LIKE(f, a)
#endif

/** Fills err (when non-NULL) with status and a printf-formatted message; returns status. */
rb_status rb_error_set(rb_error *err, rb_status status, const char *fmt, ...) RB_PRINTF_LIKE(3, 4);

/** Clears err (status RB_OK, empty message). */
void rb_error_clear(rb_error *err);

#endif
