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
 * value relative; a candidate whose distance to x is not clear of the interval's edge by that
 * margin, or a digit that is not clear of a rounding tie, goes to the exact slow path (printf and
 * strtod), as do subnormal numbers (fewer bits: shorter decimals than 15 digits) and scales
 * beyond 10^54. The slow path starts at the digits the fast path could not decide (the shorter
 * ones were proved not to read back): most of its cases are ties at 17 digits (2 % of the values
 * of a simulation CSV), where one %.17g suffices; starting at 15 digits each time, the slow path
 * took 90 % of the time of csv_double (callgrind, the n = 16 simulate CSV).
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
    char d[24];
    int nd = p, n = 0;

    while (nd > 1 && m % 10 == 0) {
        m /= 10;
        nd--;
    }
    for (int i = nd - 1; i >= 0; i--, m /= 10)
        d[i] = (char)('0' + m % 10);
    if (negative)
        buf[n++] = '-';
    if (x < -4 || x >= p) { /* d.ddde+XX */
        int e = x < 0 ? -x : x, ne = e >= 100 ? 3 : 2;
        buf[n++] = d[0];
        if (nd > 1)
            buf[n++] = '.';
        for (int i = 1; i < nd; i++)
            buf[n++] = d[i];
        buf[n++] = 'e';
        buf[n++] = x < 0 ? '-' : '+';
        for (int i = ne - 1; i >= 0; i--, e /= 10)
            buf[n + i] = (char)('0' + e % 10);
        n += ne;
    } else if (x >= 0) { /* ddd.ddd */
        for (int i = 0; i <= x; i++)
            buf[n++] = i < nd ? d[i] : '0';
        if (nd > x + 1)
            buf[n++] = '.';
        for (int i = x + 1; i < nd; i++)
            buf[n++] = d[i];
    } else { /* 0.000ddd */
        buf[n++] = '0';
        buf[n++] = '.';
        for (int i = 0; i < -x - 1; i++)
            buf[n++] = '0';
        for (int i = 0; i < nd; i++)
            buf[n++] = d[i];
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

/* The integer nearest to y (>= 0), or UINT64_MAX when y is within tol of a tie. */
static uint64_t nearest(long double y, long double tol)
{
    const uint64_t f = (uint64_t)y; /* floor: 0 <= y < 2^64 */
    const long double frac = y - (long double)f;
    if (fabsl(frac - 0.5L) <= tol)
        return UINT64_MAX;
    return f + (frac > 0.5L);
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
    const long double ax = fabsl((long double)x);
    int e2, x10;
    const int power_of_two = frexp(fabs(x), &e2) == 0.5, negative = x < 0;
    long double y;
    const long double half = ldexpl(1.0L, e2 - 54); /* half the spacing of the doubles at ax */

    /* x10: the decimal exponent of the first digit, y = |x| 10^(16 - x10) in [1e16, 1e17) */
    x10 = (int)floor((e2 - 1) * 0.30102999566398120);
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
        const int below = (long double)m < yp; /* the decimal is below |x| */
        if (m == UINT64_MAX) /* near a rounding tie at p digits */
            return p;
        if (m == ten_p[p]) { /* rounded up to the next power of ten */
            m = ten_p[p - 1];
            xp++;
        }
        if (p == 17) {
            format_g(buf, negative, m, p, xp); /* 17 digits always read back */
            return 0;
        }
        trip t = reads_back(m, xp - p + 1, ax, half, power_of_two);
        if (t == FAILS && p == 16 && power_of_two && below) {
            /* below a power of two the interval is lopsided: the next decimal up may be in it */
            if (++m == ten_p[p]) {
                m = ten_p[p - 1];
                xp++;
            }
            t = reads_back(m, xp - p + 1, ax, half, power_of_two);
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
