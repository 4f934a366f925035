/* One output of a command: replaced atomically, or written through (see atomic_file.h). */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "atomic_file.h"

enum mode { MODE_REPLACE, MODE_THROUGH, MODE_STDOUT };

struct atomic_file {
    char *path;   /* the name given */
    char *target; /* MODE_REPLACE: the file replaced (symbolic links followed) */
    char *temp;   /* the temporary file, or NULL (MODE_THROUGH: made on demand in $TMPDIR) */
    FILE *stream;
    enum mode mode;
    int finished;          /* atomic_file_finish succeeded */
    int slot;              /* index in live_temps, or -1 */
    int exists;            /* the target existed: dev/ino are its own, else its directory's */
    int chardev;           /* written through to a character device */
    dev_t dev;
    ino_t ino;
    const char *base;      /* the target's last component (in target), when !exists */
};

/*
 * The temporary names of the open files, for atomic_file_remove_all_temps (which may run in a
 * signal handler: it only reads these pointers and calls unlink).
 */
#define MAX_LIVE 32
static char *volatile live_temps[MAX_LIVE];
static volatile sig_atomic_t catch_interrupts, interrupted;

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

static void unregister_temp(atomic_file *f)
{
    if (f->slot >= 0)
        live_temps[f->slot] = NULL;
    f->slot = -1;
}

void atomic_file_remove_all_temps(void)
{
    for (int k = 0; k < MAX_LIVE; k++) {
        char *t = live_temps[k];
        if (t)
            unlink(t);
    }
}

/* Monotonic milliseconds, async-signal-safe (clock_gettime is). */
static long long now_ms(void)
{
    struct timespec t;
    if (clock_gettime(CLOCK_MONOTONIC, &t) != 0)
        return 0;
    return (long long)t.tv_sec * 1000 + t.tv_nsec / 1000000;
}

static volatile long long interrupted_ms;

static void on_signal(int sig)
{
    if (catch_interrupts && (sig == SIGINT || sig == SIGTERM)) {
        if (!interrupted) {
            interrupted_ms = now_ms();
            interrupted = sig; /* the command stops at its next callback */
            return;
        }
        /* The same interrupt delivered twice (timeout(1) signals the child and then its
         * process group) is not a second request: only one 1 s later or more kills. */
        if (now_ms() - interrupted_ms < 1000)
            return;
    }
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

void atomic_file_catch_interrupts(int on) { catch_interrupts = on != 0; }
int atomic_file_interrupted(void) { return interrupted; }

static void release(atomic_file *f)
{
    unregister_temp(f);
    free(f->temp);
    free(f->target);
    free(f->path);
    free(f);
}

static char *copy_of(const char *s, size_t n)
{
    char *c = malloc(n + 1);
    if (c) {
        memcpy(c, s, n);
        c[n] = '\0';
    }
    return c;
}

/* The file `path` names after following symbolic links (also a link to a file not made yet);
 * NULL with errno set on failure. */
static char *follow_links(const char *path)
{
    char *cur = copy_of(path, strlen(path));
    for (int depth = 0; cur && depth < 40; depth++) {
        struct stat st;
        char link[PATH_MAX];
        ssize_t n;
        if (lstat(cur, &st) != 0)
            return errno == ENOENT ? cur : (free(cur), NULL);
        if (!S_ISLNK(st.st_mode))
            return cur;
        if ((n = readlink(cur, link, sizeof link - 1)) < 0) {
            free(cur);
            return NULL;
        }
        link[n] = '\0';
        const char *slash = strrchr(cur, '/');
        char *next;
        if (link[0] == '/' || !slash) {
            next = copy_of(link, (size_t)n);
        } else {
            size_t d = (size_t)(slash - cur) + 1;
            next = malloc(d + (size_t)n + 1);
            if (next) {
                memcpy(next, cur, d);
                memcpy(next + d, link, (size_t)n + 1);
            }
        }
        free(cur);
        cur = next;
    }
    if (cur) {
        free(cur);
        errno = ELOOP;
    }
    return NULL;
}

/* The directory part of path ("." when there is none). */
static char *directory_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    if (!slash)
        return copy_of(".", 1);
    return copy_of(path, slash == path ? 1 : (size_t)(slash - path));
}

static int fail_open(atomic_file *f, char *err, size_t errsz, const char *why)
{
    snprintf(err, errsz, "cannot write '%s': %s", f->path, why);
    release(f);
    return -1;
}

#define FAIL_OPEN(why)                                                                             \
    do {                                                                                           \
        fail_open(f, err, errsz, why);                                                             \
        return NULL;                                                                               \
    } while (0)

/* MODE_REPLACE: the temporary file beside the target. */
static int open_replace(atomic_file *f, char *err, size_t errsz)
{
    static const char suffix[] = ".tmp.XXXXXX";
    size_t len = strlen(f->target);
    struct stat st;
    mode_t mask;
    int fd;

    if (!(f->temp = malloc(len + sizeof suffix)))
        return fail_open(f, err, errsz, "out of memory");
    memcpy(f->temp, f->target, len);
    memcpy(f->temp + len, suffix, sizeof suffix);
    if ((fd = mkstemp(f->temp)) < 0) {
        int e = errno;
        free(f->temp);
        f->temp = NULL;
        return fail_open(f, err, errsz, strerror(e));
    }
    f->slot = register_temp(f->temp);
    /* mkstemp makes the file 0600; give it the permissions a plain fopen would. */
    mask = umask(0);
    umask(mask);
    (void)fchmod(fd, 0666 & ~mask);
    if (!f->exists) {
        char *dir = directory_of(f->target);
        if (dir && stat(dir, &st) == 0) {
            f->dev = st.st_dev;
            f->ino = st.st_ino;
        }
        free(dir);
        f->base = strrchr(f->target, '/') ? strrchr(f->target, '/') + 1 : f->target;
    }
    if (!(f->stream = fdopen(fd, "w"))) {
        int e = errno;
        close(fd);
        unlink(f->temp);
        return fail_open(f, err, errsz, strerror(e));
    }
    return 0;
}

/* MODE_THROUGH: the device or FIFO itself (a FIFO waits here for its reader). */
static int open_through(atomic_file *f, char *err, size_t errsz)
{
    int fd = open(f->target, O_WRONLY | O_NOCTTY | O_CLOEXEC);
    if (fd < 0)
        return fail_open(f, err, errsz, strerror(errno));
    if (!(f->stream = fdopen(fd, "w"))) {
        int e = errno;
        close(fd);
        return fail_open(f, err, errsz, strerror(e));
    }
    return 0;
}

atomic_file *atomic_file_open(const char *path, char *err, size_t errsz)
{
    atomic_file *f = calloc(1, sizeof *f);
    struct stat st;

    if (!f || !(f->path = copy_of(path, strlen(path)))) {
        snprintf(err, errsz, "cannot write '%s': out of memory", path);
        free(f);
        return NULL;
    }
    f->slot = -1;
    if (strcmp(path, "-") == 0) {
        f->mode = MODE_STDOUT;
        f->stream = stdout;
        return f;
    }
    if (!(f->target = follow_links(path)))
        FAIL_OPEN(strerror(errno));
    if (stat(f->target, &st) == 0) {
        f->exists = 1;
        f->dev = st.st_dev;
        f->ino = st.st_ino;
        if (S_ISDIR(st.st_mode))
            FAIL_OPEN("it is a directory (give a file name)");
        if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
            f->mode = MODE_THROUGH;
            f->chardev = S_ISCHR(st.st_mode);
            return open_through(f, err, errsz) ? NULL : f;
        }
        if (!S_ISREG(st.st_mode))
            FAIL_OPEN("not a regular file, character device or FIFO");
    }
    f->mode = MODE_REPLACE;
    return open_replace(f, err, errsz) ? NULL : f;
}

FILE *atomic_file_stream(atomic_file *f) { return f->stream; }
const char *atomic_file_path(const atomic_file *f) { return f->path; }
int atomic_file_replaces(const atomic_file *f) { return f->mode == MODE_REPLACE; }

const char *atomic_file_temp_path(atomic_file *f)
{
    if (!f->temp && f->mode != MODE_REPLACE) {
        const char *dir = getenv("TMPDIR");
        size_t n;
        int fd;
        dir = dir && *dir ? dir : "/tmp";
        n = strlen(dir) + sizeof "/rotbeam-output-XXXXXX";
        if (!(f->temp = malloc(n)))
            return NULL;
        snprintf(f->temp, n, "%s/rotbeam-output-XXXXXX", dir);
        if ((fd = mkstemp(f->temp)) < 0) {
            free(f->temp);
            f->temp = NULL;
            return NULL;
        }
        close(fd);
        f->slot = register_temp(f->temp);
    }
    return f->temp;
}

int atomic_file_same(const atomic_file *a, const atomic_file *b)
{
    if (a->mode == MODE_STDOUT || b->mode == MODE_STDOUT)
        return a->mode == b->mode;
    if (a->chardev || b->chardev || a->exists != b->exists)
        return 0;
    if (a->dev != b->dev || a->ino != b->ino)
        return 0;
    return a->exists || strcmp(a->base, b->base) == 0;
}

int atomic_file_is(const atomic_file *f, const char *path)
{
    struct stat st;
    return f->mode != MODE_STDOUT && f->exists && !f->chardev && stat(path, &st) == 0 &&
           st.st_dev == f->dev && st.st_ino == f->ino;
}

/* Appends the bytes of the file `from` to the stream `to`. Returns 0 or an errno value. */
static int copy_into(const char *from, FILE *to)
{
    char buf[65536];
    size_t n;
    int e = 0;
    FILE *in = fopen(from, "rb");
    if (!in)
        return errno;
    while ((n = fread(buf, 1, sizeof buf, in)) > 0)
        if (fwrite(buf, 1, n, to) != n) {
            e = errno ? errno : EIO;
            break;
        }
    if (!e && ferror(in))
        e = errno ? errno : EIO;
    fclose(in);
    return e;
}

/* Flushes (and fsyncs when `sync`) and closes s (not stdout: only flushed). Returns 0 or the
 * errno of the first failure (EIO for an earlier write error). */
static int close_stream(FILE *s, int sync, int keep_open)
{
    int e = 0;
    if (ferror(s))
        e = EIO;
    else if (fflush(s) != 0)
        e = errno ? errno : EIO;
    else if (sync && fsync(fileno(s)) != 0 && errno != EINVAL && errno != EROFS)
        e = errno;
    if (!keep_open && fclose(s) != 0 && !e)
        e = errno ? errno : EIO;
    return e;
}

int atomic_file_finish(atomic_file *f, char *err, size_t errsz)
{
    FILE *s = f->stream;
    int e = 0;

    if (!s)
        return f->finished ? 0 : (snprintf(err, errsz, "cannot write '%s'", f->path), -1);
    errno = 0;
    if (f->mode != MODE_REPLACE && f->temp)
        e = copy_into(f->temp, s);
    f->stream = NULL;
    if (!e)
        e = close_stream(s, f->mode == MODE_REPLACE, f->mode == MODE_STDOUT);
    else if (f->mode != MODE_STDOUT)
        fclose(s);
    if (e) {
        if (f->mode == MODE_STDOUT)
            snprintf(err, errsz, "cannot write to standard output: %s", strerror(e));
        else
            snprintf(err, errsz, "cannot write '%s': %s", f->path,
                     e == EIO && f->mode == MODE_REPLACE ? "a write failed" : strerror(e));
        return -1;
    }
    f->finished = 1;
    return 0;
}

/* Makes the rename durable; failures here (e.g. file systems without directory fsync) are not
 * errors of the output itself. */
static void sync_directory(const char *path)
{
    char *dir = directory_of(path);
    int fd = dir ? open(dir, O_RDONLY | O_DIRECTORY) : -1;
    free(dir);
    if (fd >= 0) {
        (void)fsync(fd);
        close(fd);
    }
}

int atomic_file_publish(atomic_file *f, char *err, size_t errsz)
{
    if (!f->finished) {
        snprintf(err, errsz, "cannot write '%s': not finished", f->path);
        atomic_file_abort(f);
        return -1;
    }
    if (f->mode == MODE_REPLACE) {
        if (rename(f->temp, f->target) != 0) {
            snprintf(err, errsz, "cannot write '%s': %s", f->path, strerror(errno));
            atomic_file_abort(f);
            return -1;
        }
        unregister_temp(f);
        sync_directory(f->target);
    } else if (f->temp) {
        unlink(f->temp);
    }
    release(f);
    return 0;
}

int atomic_file_commit(atomic_file *f, char *err, size_t errsz)
{
    if (atomic_file_finish(f, err, errsz) != 0) {
        atomic_file_abort(f);
        return -1;
    }
    return atomic_file_publish(f, err, errsz);
}

int atomic_file_keep_as(atomic_file *f, const char *partial, char *err, size_t errsz)
{
    int e = 0;
    if (f->mode != MODE_REPLACE || !f->stream) {
        atomic_file_abort(f);
        snprintf(err, errsz, "cannot write '%s': not a file output", partial);
        return -1;
    }
    e = close_stream(f->stream, 1, 0);
    f->stream = NULL;
    if (!e && rename(f->temp, partial) != 0)
        e = errno;
    if (e)
        snprintf(err, errsz, "cannot write '%s': %s", partial, strerror(e));
    else
        unregister_temp(f);
    if (e)
        unlink(f->temp);
    release(f);
    return e ? -1 : 0;
}

void atomic_file_abort(atomic_file *f)
{
    if (!f)
        return;
    if (f->stream && f->mode != MODE_STDOUT)
        fclose(f->stream);
    if (f->temp)
        unlink(f->temp);
    release(f);
}
