/*
 * Number formatting for CSV output (see csv.h).
 *
 * The digits: a decimal of p significant digits reads back as x when it lies inside x's
 * rounding interval (half an ulp either side; a quarter below a power of two, whose lower
 * neighbour is closer). Between 1e-308 and 1e308 the p-digit decimals are spaced more widely than
 * the doubles for p <= 15, so when any decimal of 15 or fewer digits reads back, it is the
 * nearest 15-digit one (%.15g without its trailing zeros); at p = 16 the nearest is the one to
 * try, and below a power of two also the next one up; 17 digits always read back. So the
 * shortest text is the first of at most four candidates that reads back.
 *
 * The fast path decides this in x87 extended precision (64-bit significand) instead of by
 * printf and strtod (exact, but ~1 us a value with glibc's multiple precision): the scaled
 * value |x| 10^k and a candidate's value M 10^s each take at most two correctly rounded
 * operations with exact powers of ten (10^27 is exact), so each is within 3 * 2^-64 of the true
 * value relative. A candidate whose distance to x is not clear of the interval's edge by that
 * margin, or a digit that is not clear of a rounding tie (about 2 % of the values of a
 * simulation CSV, most of them at 17 digits), is decided exactly instead: the decimal n 10^s
 * against the binary k 2^f (an interval edge, or twice x against a midpoint) in big integers of
 * at most 1536 bits (n 5^s 2^s: the power of five to the side where it is positive, the common
 * power of two taken out). Only subnormal numbers (fewer bits: shorter decimals than 15 digits)
 * and scales beyond 10^54 (|x| below about 1e-38 or above 1e70) go to the slow path, printf and
 * strtod. On the 30 015 values of the n = 16 simulate CSV, best of 15 passes on the 2-core VM:
 * 91-96 ns a value before (printf/strtod for the close calls, frexp/ldexpl/floor calls, digit by
 * digit), 58 ns now; the exact decisions alone ~6 ns a value faster than printf/strtod for them;
 * 0 differences on 20 million random values against the printf/strtod path.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"

/* ---- the text of a decimal, as printf's %.{p}g writes it -------------------------------- */

/* sign, then m (exactly p digits) times 10^(x - p + 1), x the exponent of the first digit */
static void format_g(char buf[CSV_DOUBLE_SIZE], int negative, uint64_t m, int p, int x)
{
    static const char pairs[] = "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
                                "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
                                "8081828384858687888990919293949596979899";
    char d[24];
    int nd = p, n = 0;
    while (nd > 1 && m % 10 == 0) {
        m /= 10;
        nd--;
    }
    int i = nd;
    for (; i >= 2; i -= 2, m /= 100) /* two digits a division */
        memcpy(d + i - 2, pairs + 2 * (m % 100), 2);
    if (i == 1)
        d[0] = (char)('0' + m);
    if (negative)
        buf[n++] = '-';
    if (x < -4 || x >= p) { /* d.ddde+XX */
        int e = x < 0 ? -x : x;
        buf[n++] = d[0];
        if (nd > 1)
            buf[n++] = '.';
        memcpy(buf + n, d + 1, (size_t)(nd - 1));
        n += nd - 1;
        buf[n++] = 'e';
        buf[n++] = x < 0 ? '-' : '+';
        if (e >= 100) {
            buf[n++] = (char)('0' + e / 100);
            e %= 100;
        }
        memcpy(buf + n, pairs + 2 * e, 2);
        n += 2;
    } else if (x >= 0) { /* ddd.ddd */
        for (int k = 0; k <= x; k++)
            buf[n++] = k < nd ? d[k] : '0';
        if (nd > x + 1)
            buf[n++] = '.';
        for (int k = x + 1; k < nd; k++)
            buf[n++] = d[k];
    } else { /* 0.000ddd */
        buf[n++] = '0';
        buf[n++] = '.';
        for (int k = 0; k < -x - 1; k++)
            buf[n++] = '0';
        memcpy(buf + n, d, (size_t)nd);
        n += nd;
    }
    buf[n] = '\0';
}

/* ---- the exact slow path: printf and strtod --------------------------------------------- */

/* The 16-digit decimal just above |x|'s nearest one (%.15e plus one in the last digit). */
static int next_16_up(char buf[CSV_DOUBLE_SIZE], double x)
{
    char t[CSV_DOUBLE_SIZE];
    uint64_t m = 0;
    int e = 0;

    snprintf(t, sizeof t, "%.15e", fabs(x));
    for (const char *c = t; *c && *c != 'e'; c++)
        if (*c >= '0' && *c <= '9')
            m = 10 * m + (uint64_t)(*c - '0');
    e = atoi(strchr(t, 'e') + 1);
    if (++m == 10000000000000000ULL) {
        m /= 10;
        e++;
    }
    format_g(buf, signbit(x) != 0, m, 16, e);
    return strtod(buf, NULL) == x;
}

/* From p0 digits on (the fast path excluded fewer; 1 for a subnormal number): the first %.{p}g
   that reads back. 17 digits always do (no strtod needed there). */
static void slow(char buf[CSV_DOUBLE_SIZE], double x, int p0)
{
    const int subnormal = fabs(x) < DBL_MIN;
    int mantissa_bits;
    const int power_of_two = frexp(fabs(x), &mantissa_bits) == 0.5;

    for (int p = p0; p <= 17; p++) {
        snprintf(buf, CSV_DOUBLE_SIZE, "%.*g", p, x);
        if (p == 17)
            return;
        const double back = strtod(buf, NULL);
        if (back == x)
            return;
        if (p == 16 && power_of_two && !subnormal && fabs(back) < fabs(x) && next_16_up(buf, x))
            return;
    }
}

/* ---- the fast path ---------------------------------------------------------------------- */

#if LDBL_MANT_DIG >= 64

#define POW10_EXACT 27 /* 10^27 = 2^27 5^27 and 5^27 < 2^64: exact in long double */
#define SCALE_MAX (2 * POW10_EXACT)
#define U (1.0L / 18446744073709551616.0L) /* 2^-64, the unit round-off of long double */

/* 10^k for k = 0..POW10_EXACT, each exact */
static const long double pow10_table[POW10_EXACT + 1] = {
    1e0L,  1e1L,  1e2L,  1e3L,  1e4L,  1e5L,  1e6L,  1e7L,  1e8L,  1e9L,  1e10L, 1e11L, 1e12L, 1e13L,
    1e14L, 1e15L, 1e16L, 1e17L, 1e18L, 1e19L, 1e20L, 1e21L, 1e22L, 1e23L, 1e24L, 1e25L, 1e26L, 1e27L};

/* v 10^k with k in -SCALE_MAX..SCALE_MAX: two rounded operations at most. */
static long double scale10(long double v, int k)
{
    const int a = k < 0 ? -k : k, first = a > POW10_EXACT ? POW10_EXACT : a;
    const long double p1 = pow10_table[first], p2 = pow10_table[a - first];
    if (k >= 0)
        return a > POW10_EXACT ? v * p1 * p2 : v * p1;
    return a > POW10_EXACT ? v / p1 / p2 : v / p1;
}

typedef enum { FAILS = 0, READS_BACK = 1, UNSURE = -1 } trip;

/* Does m 10^s read back as ax (> 0, normal; e2 its binary exponent of frexp)? */
static trip reads_back(uint64_t m, int s, long double ax, long double half, int power_of_two)
{
    if (s < -SCALE_MAX || s > SCALE_MAX)
        return UNSURE;
    const long double c = scale10((long double)m, s), diff = c - ax; /* diff exact (Sterbenz) */
    if (power_of_two && diff < 0)
        half /= 2;
    const long double margin = 4 * U * ax, d = fabsl(diff);
    if (d < half - margin)
        return READS_BACK;
    if (d > half + margin)
        return FAILS;
    return UNSURE;
}

/* The integer nearest to y (0 <= y < 2^63), or UINT64_MAX when y is within tol of a tie. llrintl
   rounds in the current mode (to nearest): |y - r| <= 1/2, and y - r is exact (y < 2^57 has its
   fraction in the 64-bit significand). A single fistp with -fno-math-errno (CMakeLists.txt). */
static uint64_t nearest(long double y, long double tol)
{
    const long long r = llrintl(y);
    const long double frac = y - (long double)r;
    if (0.5L - fabsl(frac) <= tol)
        return UINT64_MAX;
    return (uint64_t)r;
}

/* frexp's exponent of a normal x (|x| = f 2^e2, 1/2 <= f < 1), read off its bits; *power_of_two
   when |x| is one. */
static int binary_exponent(double x, int *power_of_two)
{
    uint64_t b;
    memcpy(&b, &x, sizeof b);
    *power_of_two = (b & 0xFFFFFFFFFFFFFULL) == 0;
    return (int)((b >> 52) & 0x7FF) - 1022;
}

/* The 53-bit significand M of a normal x, |x| = M 2^(e2 - 53). */
static uint64_t significand_bits(double x)
{
    uint64_t b;
    memcpy(&b, &x, sizeof b);
    return (b & 0xFFFFFFFFFFFFFULL) | (1ULL << 52);
}

/* 2^k (-1074 <= k <= 1023), exactly: from the bits of a double when k is a normal exponent. */
static long double pow2l(int k)
{
    if (k < -1022)
        return ldexpl(1.0L, k);
    const uint64_t b = (uint64_t)(k + 1023) << 52;
    double d;
    memcpy(&d, &b, sizeof d);
    return d;
}

/* floor((e2 - 1) log10(2)) or one less/more (78913 / 2^18 = 0.3010292...): the first guess of
   the decimal exponent, corrected by the caller. */
static int decimal_exponent_guess(int e2)
{
    const long q = (long)(e2 - 1) * 78913L;
    return q >= 0 ? (int)(q >> 18) : -(int)((-q + 262143L) >> 18);
}

/* ---- exact decisions where the x87 values are too close to call ------------------------- */
/* n 10^s against k 2^f in big integers (32-bit limbs): whether a decimal reads back (against
   the edges of x's rounding interval) and which of two decimals is nearer (against their
   midpoint). In the fast path's range the numbers need fewer than 700 bits. */
#define BIG_LIMBS 48
typedef struct big {
    uint32_t d[BIG_LIMBS];
    int n; /* limbs in use; d[n - 1] != 0 unless the number is 0 */
} big;

static void big_set(big *b, uint64_t v)
{
    b->d[0] = (uint32_t)v;
    b->d[1] = (uint32_t)(v >> 32);
    b->n = b->d[1] ? 2 : 1;
}

/* b *= m; -1 when it does not fit */
static int big_mul(big *b, uint32_t m)
{
    uint64_t carry = 0;
    for (int i = 0; i < b->n; i++) {
        const uint64_t t = (uint64_t)b->d[i] * m + carry;
        b->d[i] = (uint32_t)t;
        carry = t >> 32;
    }
    if (carry) {
        if (b->n == BIG_LIMBS)
            return -1;
        b->d[b->n++] = (uint32_t)carry;
    }
    return 0;
}

/* b *= 5^e (e >= 0), thirteen fives at a time (5^13 < 2^32) */
static int big_pow5(big *b, int e)
{
    static const uint32_t p5[14] = {1u,       5u,        25u,        125u,       625u,       3125u,     15625u,
                                    78125u,   390625u,   1953125u,   9765625u,   48828125u, 244140625u,
                                    1220703125u};
    for (; e > 0; e -= 13)
        if (big_mul(b, p5[e > 13 ? 13 : e]) != 0)
            return -1;
    return 0;
}

/* b <<= k bits (k >= 0) */
static int big_shl(big *b, int k)
{
    const int w = k / 32, r = k % 32;
    if (b->n + w + 1 > BIG_LIMBS)
        return -1;
    b->d[b->n + w] = 0;
    for (int i = b->n - 1; i >= 0; i--) {
        const uint32_t v = b->d[i];
        if (r)
            b->d[i + w + 1] |= v >> (32 - r);
        b->d[i + w] = v << r;
    }
    for (int i = 0; i < w; i++)
        b->d[i] = 0;
    b->n += w + 1;
    while (b->n > 1 && b->d[b->n - 1] == 0)
        b->n--;
    return 0;
}

static int big_cmp(const big *a, const big *b)
{
    if (a->n != b->n)
        return a->n < b->n ? -1 : 1;
    for (int i = a->n - 1; i >= 0; i--)
        if (a->d[i] != b->d[i])
            return a->d[i] < b->d[i] ? -1 : 1;
    return 0;
}

/* The sign of n 10^s - k 2^f, exactly; 2 when the numbers do not fit. n 10^s = n 5^s 2^s: the
   power of five goes to the side where its exponent is positive, then the common power of two
   is taken out. */
static int compare_exact(uint64_t n, int s, uint64_t k, int f)
{
    big a, b;
    big_set(&a, n);
    big_set(&b, k);
    if ((s >= 0 ? big_pow5(&a, s) : big_pow5(&b, -s)) != 0)
        return 2;
    const int lo = s < f ? s : f;
    if (big_shl(&a, s - lo) != 0 || big_shl(&b, f - lo) != 0)
        return 2;
    return big_cmp(&a, &b);
}

/* |x| = M 2^E, M its 53-bit significand (x normal) */
typedef struct binary {
    uint64_t M;
    int E, power_of_two;
} binary;

/* Does m 10^s read back as |x|, exactly: inside x's rounding interval, or on one of its edges
   with M even (strtod rounds a tie to the even significand; the neighbour's is odd). Below a
   power of two the lower edge is a quarter of the spacing above x's lower neighbour. */
static trip reads_back_exact(uint64_t m, int s, const binary *x)
{
    const int hi = compare_exact(m, s, 2 * x->M + 1, x->E - 1);
    const int lo = x->power_of_two ? compare_exact(m, s, 4 * x->M - 1, x->E - 2)
                                   : compare_exact(m, s, 2 * x->M - 1, x->E - 1);
    if (hi == 2 || lo == 2)
        return UNSURE;
    if (hi < 0 && lo > 0)
        return READS_BACK;
    return (hi == 0 || lo == 0) && x->M % 2 == 0 ? READS_BACK : FAILS;
}

/* The nearer to |x| of the p-digit decimals m 10^s and (m + 1) 10^s around the x87 value yp
   (too near their midpoint to call), ties to the even one as printf does; UINT64_MAX: cannot
   tell. yp - 1/2 is exact and within the tie tolerance of m. */
static uint64_t nearest_exact(long double yp, int s, const binary *x)
{
    const uint64_t m = (uint64_t)llrintl(yp - 0.5L);
    const int c = compare_exact(2 * m + 1, s, x->M, x->E + 1); /* 2 (m + 1/2) 10^s against 2 |x| */
    if (c == 2)
        return UINT64_MAX;
    if (c == 0)
        return m % 2 == 0 ? m : m + 1;
    return c > 0 ? m : m + 1;
}

/* reads_back, then exactly when the x87 values cannot tell */
static trip decide(uint64_t m, int s, long double ax, long double half, const binary *x)
{
    const trip t = reads_back(m, s, ax, half, x->power_of_two);
    return t == UNSURE ? reads_back_exact(m, s, x) : t;
}

/* Whether long double arithmetic keeps its 64-bit significand here: not under an emulator that
   computes x87 operations in double precision (valgrind does), nor with the x87 precision control
   set to 53 bits; the fast path's margins assume it, so without it every value takes the slow,
   exact path. Checked at every call, at run time (x is finite: 1 + 0 x is one the compiler cannot
   fold), since a library may change the precision control at any time. */
static int extended_precision(double x)
{
    const long double one = 1.0L + (long double)(0.0 * x);
    return one + 0x1p-63L != one;
}

/* 0 when the shortest text of x (finite, non-zero, normal) is in buf; else the number of
   digits from which the slow path must try (the fast path proved that fewer do not read back). */
static int fast(char buf[CSV_DOUBLE_SIZE], double x)
{
    static const uint64_t ten_p[18] = {1ULL, 10ULL, 100ULL, 1000ULL, 10000ULL, 100000ULL, 1000000ULL,
                                       10000000ULL, 100000000ULL, 1000000000ULL, 10000000000ULL,
                                       100000000000ULL, 1000000000000ULL, 10000000000000ULL,
                                       100000000000000ULL, 1000000000000000ULL, 10000000000000000ULL,
                                       100000000000000000ULL};
    if (!extended_precision(x))
        return 15;
    const long double ax = fabsl((long double)x);
    int power_of_two, x10;
    const int e2 = binary_exponent(x, &power_of_two), negative = x < 0;
    const binary bx = {significand_bits(x), e2 - 53, power_of_two};
    long double y;
    const long double half = pow2l(e2 - 54); /* half the spacing of the doubles at ax */

    /* x10: the decimal exponent of the first digit, y = |x| 10^(16 - x10) in [1e16, 1e17) */
    x10 = decimal_exponent_guess(e2);
    for (int tries = 0;; tries++) {
        if (tries == 3 || 16 - x10 < -SCALE_MAX || 16 - x10 > SCALE_MAX)
            return 15;
        y = scale10(ax, 16 - x10);
        if (y < 1e16L)
            x10--;
        else if (y >= 1e17L)
            x10++;
        else
            break;
    }
    for (int p = 15; p <= 17; p++) {
        const long double yp = p == 17 ? y : y / (long double)ten_p[17 - p];
        uint64_t m = nearest(yp, 4 * U * (long double)ten_p[p]);
        int xp = x10;
        if (m == UINT64_MAX && (m = nearest_exact(yp, x10 - p + 1, &bx)) == UINT64_MAX)
            return p; /* near a rounding tie at p digits, and too large to decide exactly */
        const int below = (long double)m < yp; /* the decimal is below |x| */
        if (m == ten_p[p]) { /* rounded up to the next power of ten */
            m = ten_p[p - 1];
            xp++;
        }
        if (p == 17) {
            format_g(buf, negative, m, p, xp); /* 17 digits always read back */
            return 0;
        }
        trip t = decide(m, xp - p + 1, ax, half, &bx);
        if (t == FAILS && p == 16 && power_of_two && below) {
            /* below a power of two the interval is lopsided: the next decimal up may be in it */
            if (++m == ten_p[p]) {
                m = ten_p[p - 1];
                xp++;
            }
            t = decide(m, xp - p + 1, ax, half, &bx);
        }
        if (t == UNSURE)
            return p;
        if (t == READS_BACK) {
            format_g(buf, negative, m, p, xp);
            return 0;
        }
    }
    return 15;
}

#else
static int fast(char buf[CSV_DOUBLE_SIZE], double x)
{
    (void)buf;
    (void)x;
    return 15;
}
#endif

const char *csv_double(char buf[CSV_DOUBLE_SIZE], double x)
{
    if (!isfinite(x) || x == 0) {
        const char *t = isnan(x) ? "nan" : isinf(x) ? (x > 0 ? "inf" : "-inf") : signbit(x) ? "-0" : "0";
        memcpy(buf, t, strlen(t) + 1);
        return buf;
    }
    int p0;
    if (fabs(x) < DBL_MIN)
        slow(buf, x, 1);
    else if ((p0 = fast(buf, x)) != 0)
        slow(buf, x, p0);
    return buf;
}

int csv_write_row(FILE *out, const double *x, int n)
{
    char row[CSV_ROW_MAX * CSV_DOUBLE_SIZE], *p = row;
    if (!out || !x || n < 1 || n > CSV_ROW_MAX)
        return -1;
    for (int i = 0; i < n; i++) {
        csv_double(p, x[i] + 0.0); /* + 0.0 turns -0 into 0 */
        p += strlen(p);
        *p++ = i + 1 < n ? ',' : '\n';
    }
    const size_t len = (size_t)(p - row);
    return fwrite(row, 1, len, out) == len ? 0 : -1;
}
