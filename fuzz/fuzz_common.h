/* Shared helpers of the fuzz targets: invariant checks that abort (a libFuzzer crash). */
#ifndef ROTBEAM_FUZZ_COMMON_H
#define ROTBEAM_FUZZ_COMMON_H

#include <stddef.h>
#include <stdint.h>

#include "rotbeam.h"

/** Aborts with a message naming `what` and `detail`. */
void fuzz_fail(const char *what, const char *detail);

/**
 * The rb_error contract of a failed call: status s != RB_OK, err->status == s, the message
 * NUL-terminated inside the buffer, non-empty, a single line (no control characters).
 * On success: err->status == RB_OK. `what` names the call in the abort message.
 */
void fuzz_check_error(const char *what, rb_status s, const rb_error *err);

/** A NUL-terminated copy of data[0..size) (malloc'd; aborts when out of memory). */
char *fuzz_strndup(const uint8_t *data, size_t size);

/** Whether the input names a device or kernel file (/dev/zero as a torque table never ends:
 *  not a bug the fuzzers should report), which the targets skip. */
int fuzz_names_device(const uint8_t *data, size_t size);

/** rb_model_params and rb_model_sim_options of m, with the error contract checked; on success
 *  the results are checked against rb_params_check and rb_sim_options_check. Returns a bit
 *  mask: 1 params ok, 2 sim options ok. */
int fuzz_resolve(const rb_model *m, rb_params *p, rb_sim_options *o);

#endif
