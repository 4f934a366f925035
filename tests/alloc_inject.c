/* alloc_inject — counting, failing and leak-tracking wrappers of malloc & co (see the header). */
#include "alloc_inject.h"

#include <execinfo.h>
#include <pthread.h>
#include <unistd.h>
#include <stddef.h>
#include <stdint.h>

void *__real_malloc(size_t size);
void *__real_calloc(size_t n, size_t size);
void *__real_realloc(void *p, size_t size);
void __real_free(void *p);

void *__wrap_malloc(size_t size);
void *__wrap_calloc(size_t n, size_t size);
void *__wrap_realloc(void *p, size_t size);
void __wrap_free(void *p);

/* ---- the table of live blocks: chained hash, nodes from the real allocator ---------------- */

typedef struct block {
    void *p;
    size_t size;
    struct block *next;
} block;

#define AI_BUCKETS 4096u

static block *buckets[AI_BUCKETS];
static long live, calls, fail_at;
static long live_bytes;
static int fired;
static void *fired_stack[16]; /* where the armed failure was delivered */
static int fired_depth;
static pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;

static size_t bucket_of(const void *p)
{
    uintptr_t u = (uintptr_t)p;
    u ^= u >> 17;
    u *= (uintptr_t)0x9E3779B97F4A7C15ull;
    return (size_t)(u >> 20) % AI_BUCKETS;
}

/* Records p; returns 0 when the node cannot be allocated (p is then not tracked). */
static int track(void *p, size_t size)
{
    block *b = __real_malloc(sizeof *b);
    if (!b)
        return 0;
    size_t i = bucket_of(p);
    b->p = p;
    b->size = size;
    b->next = buckets[i];
    buckets[i] = b;
    live++;
    live_bytes += (long)size;
    return 1;
}

/* Forgets p; returns 1 when it was tracked. */
static int untrack(void *p)
{
    size_t i = bucket_of(p);
    for (block **pb = &buckets[i]; *pb; pb = &(*pb)->next) {
        if ((*pb)->p == p) {
            block *b = *pb;
            *pb = b->next;
            live--;
            live_bytes -= (long)b->size;
            __real_free(b);
            return 1;
        }
    }
    return 0;
}

/* Counts one allocation call; 1 when this one is to fail. */
static int should_fail(void)
{
    calls++;
    if (fail_at > 0 && calls == fail_at) {
        fired = 1;
        fired_depth = backtrace(fired_stack, 16);
        return 1;
    }
    return 0;
}

/* ---- the wrappers ------------------------------------------------------------------------- */

void *__wrap_malloc(size_t size)
{
    pthread_mutex_lock(&lock);
    void *p = should_fail() ? NULL : __real_malloc(size);
    if (p)
        track(p, size);
    pthread_mutex_unlock(&lock);
    return p;
}

void *__wrap_calloc(size_t n, size_t size)
{
    pthread_mutex_lock(&lock);
    void *p = should_fail() ? NULL : __real_calloc(n, size);
    if (p)
        track(p, n * size);
    pthread_mutex_unlock(&lock);
    return p;
}

void *__wrap_realloc(void *old, size_t size)
{
    pthread_mutex_lock(&lock);
    void *p = NULL;
    if (!should_fail()) {
        p = __real_realloc(old, size);
        if (p || size == 0) {
            int was_tracked = old ? untrack(old) : 1;
            if (p && was_tracked)
                track(p, size);
        }
    }
    pthread_mutex_unlock(&lock);
    return p;
}

void __wrap_free(void *p)
{
    if (!p)
        return;
    pthread_mutex_lock(&lock);
    untrack(p);
    pthread_mutex_unlock(&lock);
    __real_free(p);
}

/* ---- control ------------------------------------------------------------------------------ */

void ai_reset(void) { ai_arm(0); }

void ai_arm(long k)
{
    pthread_mutex_lock(&lock);
    calls = 0;
    fired = 0;
    fired_depth = 0;
    fail_at = k > 0 ? k : 0;
    pthread_mutex_unlock(&lock);
}

long ai_calls(void)
{
    pthread_mutex_lock(&lock);
    long c = calls;
    pthread_mutex_unlock(&lock);
    return c;
}

int ai_fired(void)
{
    pthread_mutex_lock(&lock);
    int f = fired;
    pthread_mutex_unlock(&lock);
    return f;
}

long ai_live(void)
{
    pthread_mutex_lock(&lock);
    long l = live;
    pthread_mutex_unlock(&lock);
    return l;
}

long ai_live_bytes(void)
{
    pthread_mutex_lock(&lock);
    long l = live_bytes;
    pthread_mutex_unlock(&lock);
    return l;
}

void ai_print_fired_stack(void)
{
    if (fired_depth > 0)
        backtrace_symbols_fd(fired_stack, fired_depth, STDERR_FILENO);
}
