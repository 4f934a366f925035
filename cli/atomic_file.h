/*
 * atomic_file.h — output files that appear complete or not at all.
 *
 * atomic_file_open creates "PATH.tmp.XXXXXX" beside PATH; everything is written there;
 * atomic_file_commit flushes, fsyncs, closes and renames it onto PATH; atomic_file_abort (and a
 * failing commit) removes it. A reader of PATH never sees a half-written file, and a failed run
 * leaves PATH as it was.
 *
 * Writers that open files by name themselves (PLplot) write to atomic_file_temp_path() and leave
 * the stream alone; the commit then syncs and renames what they wrote.
 */
#ifndef ROTBEAM_CLI_ATOMIC_FILE_H
#define ROTBEAM_CLI_ATOMIC_FILE_H

#include <stddef.h>
#include <stdio.h>

typedef struct atomic_file atomic_file;

/** Creates the temporary file. NULL on failure, with the reason (naming PATH) in err. */
atomic_file *atomic_file_open(const char *path, char *err, size_t errsz);

/** The stream to write to. */
FILE *atomic_file_stream(atomic_file *f);

/** The temporary file's name ("PATH.tmp.XXXXXX"). */
const char *atomic_file_temp_path(const atomic_file *f);

/** The final name given to atomic_file_open. */
const char *atomic_file_path(const atomic_file *f);

/**
 * Flushes, fsyncs and closes the temporary file and renames it onto PATH. Always releases f.
 * Returns 0, or -1 with the reason in err (any write error seen on the stream counts) and the
 * temporary file removed.
 */
int atomic_file_commit(atomic_file *f, char *err, size_t errsz);

/** Closes and removes the temporary file and releases f. NULL is a no-op. */
void atomic_file_abort(atomic_file *f);

/**
 * Removes the temporary files of every atomic_file still open. Async-signal-safe: meant for a
 * signal handler or an exit path that cannot unwind (see atomic_file_cleanup_on_signals).
 */
void atomic_file_remove_all_temps(void);

/** Installs SIGINT/SIGTERM/SIGHUP handlers that remove open temporary files and then let the
 * signal take its default effect. */
void atomic_file_cleanup_on_signals(void);

#endif
