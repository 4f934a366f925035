/*
 * alloc_inject — allocation-failure injection for the tests (in the style of SQLite's
 * malloc-failure tests).
 *
 * A test program linked with -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free sends
 * every malloc/calloc/realloc/free made by its own objects and by the static librotbeam.a
 * through the wrappers of alloc_inject.c; allocations made inside shared libraries (libc's
 * getline, LAPACKE, OpenBLAS, SUNDIALS, inih) are not seen.
 *
 * The wrappers count allocation calls (malloc, calloc and realloc, each call one), can make
 * the k-th call from now fail (return NULL, once), and keep every block they returned in a hash
 * table so that the number of live blocks shows leaks. free() of a block the wrappers did not
 * hand out (getline's buffer, a string malloc'ed by SUNDIALS) is passed through uncounted.
 */
#ifndef ROTBEAM_TESTS_ALLOC_INJECT_H
#define ROTBEAM_TESTS_ALLOC_INJECT_H

/** Restarts the call counter and disarms. */
void ai_reset(void);
/** Restarts the call counter; the k-th allocation call from now fails (k <= 0: none fails). */
void ai_arm(long k);
/** Allocation calls since the last ai_reset / ai_arm. */
long ai_calls(void);
/** 1 when the armed failure was delivered since the last ai_arm. */
int ai_fired(void);
/** Prints to stderr the call stack of the allocation that was made to fail (if one was). */
void ai_print_fired_stack(void);
/** Blocks handed out by the wrappers and not yet freed. */
long ai_live(void);
/** Bytes in those blocks. */
long ai_live_bytes(void);

#endif
