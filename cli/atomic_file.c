/* Output files written to a temporary name and renamed when complete (see atomic_file.h). */
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "atomic_file.h"

struct atomic_file {
    char *path;
    char *temp;
    FILE *stream;
    int slot; /* index in live_temps, or -1 */
};

/*
 * The temporary names of the open files, for atomic_file_remove_all_temps (which may run in a
 * signal handler: it only reads these pointers and calls unlink).
 */
#define MAX_LIVE 16
static char *volatile live_temps[MAX_LIVE];

static int register_temp(char *temp)
{
    for (int k = 0; k < MAX_LIVE; k++) {
        if (!live_temps[k]) {
            live_temps[k] = temp;
            return k;
        }
    }
    return -1; /* still works, only without clean-up on signals */
}

static void unregister_temp(int slot)
{
    if (slot >= 0)
        live_temps[slot] = NULL;
}

void atomic_file_remove_all_temps(void)
{
    for (int k = 0; k < MAX_LIVE; k++) {
        char *t = live_temps[k];
        if (t)
            unlink(t);
    }
}

static void on_signal(int sig)
{
    atomic_file_remove_all_temps();
    signal(sig, SIG_DFL);
    raise(sig);
}

void atomic_file_cleanup_on_signals(void)
{
    static const int sigs[] = {SIGINT, SIGTERM, SIGHUP};
    for (size_t k = 0; k < sizeof sigs / sizeof sigs[0]; k++) {
        struct sigaction sa, old;
        if (sigaction(sigs[k], NULL, &old) == 0 && old.sa_handler == SIG_IGN)
            continue; /* keep signals ignored by the parent (nohup) ignored */
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_signal;
        sigemptyset(&sa.sa_mask);
        sigaction(sigs[k], &sa, NULL);
    }
}

static void release(atomic_file *f)
{
    unregister_temp(f->slot);
    free(f->temp);
    free(f->path);
    free(f);
}

atomic_file *atomic_file_open(const char *path, char *err, size_t errsz)
{
    static const char suffix[] = ".tmp.XXXXXX";
    atomic_file *f = calloc(1, sizeof *f);
    size_t len = strlen(path);
    mode_t mask;
    int fd;

    if (!f || !(f->path = malloc(len + 1)) || !(f->temp = malloc(len + sizeof suffix))) {
        snprintf(err, errsz, "cannot write '%s': out of memory", path);
        if (f) {
            free(f->path);
            free(f);
        }
        return NULL;
    }
    f->slot = -1;
    memcpy(f->path, path, len + 1);
    memcpy(f->temp, path, len);
    memcpy(f->temp + len, suffix, sizeof suffix);

    fd = mkstemp(f->temp);
    if (fd < 0) {
        snprintf(err, errsz, "cannot write '%s': %s", path, strerror(errno));
        release(f);
        return NULL;
    }
    f->slot = register_temp(f->temp);
    /* mkstemp makes the file 0600; give it the permissions a plain fopen would. */
    mask = umask(0);
    umask(mask);
    (void)fchmod(fd, 0666 & ~mask);

    f->stream = fdopen(fd, "w");
    if (!f->stream) {
        snprintf(err, errsz, "cannot write '%s': %s", path, strerror(errno));
        close(fd);
        unlink(f->temp);
        release(f);
        return NULL;
    }
    return f;
}

FILE *atomic_file_stream(atomic_file *f) { return f->stream; }
const char *atomic_file_temp_path(const atomic_file *f) { return f->temp; }
const char *atomic_file_path(const atomic_file *f) { return f->path; }

void atomic_file_abort(atomic_file *f)
{
    if (!f)
        return;
    if (f->stream)
        fclose(f->stream);
    unlink(f->temp);
    release(f);
}

/* Makes the rename durable; failures here (e.g. file systems without directory fsync) are not
 * errors of the output itself. */
static void sync_directory(const char *path)
{
    const char *slash = strrchr(path, '/');
    char *dir;
    int fd;

    if (!slash) {
        fd = open(".", O_RDONLY | O_DIRECTORY);
    } else {
        size_t n = slash == path ? 1 : (size_t)(slash - path);
        dir = malloc(n + 1);
        if (!dir)
            return;
        memcpy(dir, path, n);
        dir[n] = '\0';
        fd = open(dir, O_RDONLY | O_DIRECTORY);
        free(dir);
    }
    if (fd >= 0) {
        (void)fsync(fd);
        close(fd);
    }
}

int atomic_file_commit(atomic_file *f, char *err, size_t errsz)
{
    FILE *s = f->stream;
    int failed_errno = 0;
    const char *what = NULL;

    f->stream = NULL;
    if (ferror(s)) {
        what = "a write failed";
    } else if (fflush(s) != 0) {
        failed_errno = errno;
    } else if (fsync(fileno(s)) != 0 && errno != EINVAL && errno != EROFS) {
        failed_errno = errno;
    }
    if (fclose(s) != 0 && !what && !failed_errno)
        failed_errno = errno;
    if (!what && !failed_errno && rename(f->temp, f->path) != 0)
        failed_errno = errno;

    if (what || failed_errno) {
        snprintf(err, errsz, "cannot write '%s': %s", f->path,
                 what ? what : strerror(failed_errno));
        unlink(f->temp);
        release(f);
        return -1;
    }
    unregister_temp(f->slot);
    f->slot = -1;
    sync_directory(f->path);
    release(f);
    return 0;
}
