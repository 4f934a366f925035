/*
 * csv_double (cli/csv.c), the number text of every CSV the tool writes, against the definition
 * of the shortest round-trip text, enumerated here with printf and strtod: the fewest significant
 * digits p for which a p-digit decimal reads back as x, and of those the one nearest to x (the
 * nearest p-digit decimal, else its neighbour on the other side). Checked on random bit
 * patterns (normal and subnormal), every power of two and its neighbours (below a power of two
 * the rounding interval is lopsided: 46 of them need 16 digits with the decimal above the
 * nearest one), short decimals, values near powers of ten, and numbers of the sizes a
 * simulation writes. The text also keeps printf's %g layout: %.15g for 15 digits or fewer,
 * %.16g or %.17g otherwise (a subnormal number: %.{p}g, p its digits).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"

/* The digits of a %e text without leading and trailing zeros, into d; returns how many. */
static int digits_of(const char *s, char *d)
{
    int n = 0;
    for (; *s && *s != 'e' && *s != 'E'; s++)
        if (*s >= '1' && *s <= '9' ? 1 : *s == '0' && n > 0)
            d[n++] = *s;
    while (n > 1 && d[n - 1] == '0')
        n--;
    d[n] = '\0';
    return n;
}

/* The p-digit decimal m 10^(e - p + 1) as text. */
static void decimal(char *buf, size_t n, int negative, unsigned long long m, int p, int e)
{
    snprintf(buf, n, "%s%llue%d", negative ? "-" : "", m, e - p + 1);
}

/* The reference: the shortest text that reads back as x, the nearest to x among those; its
 * number of digits in *p. */
static void shortest(char *out, size_t n, double x, int *p_out)
{
    for (int p = 1; p <= 17; p++) {
        char t[64], c[64];
        unsigned long long m = 0;
        int e;
        snprintf(t, sizeof t, "%.*e", p - 1, fabs(x)); /* the nearest p-digit decimal */
        for (const char *s = t; *s != 'e'; s++)
            if (*s >= '0' && *s <= '9')
                m = 10 * m + (unsigned long long)(*s - '0');
        e = atoi(strchr(t, 'e') + 1);
        for (int k = 0; k < 3; k++) {
            unsigned long long mk = k == 0 ? m : k == 1 ? m - 1 : m + 1;
            if (mk == 0)
                continue;
            decimal(c, sizeof c, signbit(x) != 0, mk, p, e);
            if (strtod(c, NULL) == x) {
                snprintf(out, n, "%s", c);
                *p_out = p;
                return;
            }
        }
    }
    fail_msg("no decimal of 17 digits reads back as %a", x);
}

static int powers_of_two_needing_16_up;

static void check(double x)
{
    char got[CSV_DOUBLE_SIZE], want[64], dg[32], dw[32], layout[64];
    int p = 0;

    if (!isfinite(x) || x == 0)
        return;
    csv_double(got, x);
    shortest(want, sizeof want, x, &p);
    if (strtod(got, NULL) != x || digits_of(got, dg) != digits_of(want, dw) || strcmp(dg, dw) != 0)
        fail_msg("%a: csv_double '%s', shortest round trip '%s'", x, got, want);
    /* the layout of %g: the text %.15g, %.16g or %.17g writes when that is the decimal */
    const int precision = p < 15 && fabs(x) >= DBL_MIN ? 15 : p; /* subnormal: %.{p}g */
    snprintf(layout, sizeof layout, "%.*g", precision, x);
    if (strcmp(layout, got) != 0) {
        int m;
        if (!(p == 16 && frexp(fabs(x), &m) == 0.5 && fabs(x) >= DBL_MIN))
            fail_msg("%a: csv_double '%s', %%.%dg '%s'", x, got, precision, layout);
        powers_of_two_needing_16_up++;
    }
}

static uint64_t next_random(uint64_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 7;
    *s ^= *s << 17;
    return *s;
}

static double from_bits(uint64_t b)
{
    double x;
    memcpy(&x, &b, sizeof x);
    return x;
}

static void test_random_bits(void **state)
{
    (void)state;
    uint64_t s = 0x9e3779b97f4a7c15ULL;
    for (int i = 0; i < 20000; i++)
        check(from_bits(next_random(&s)));
    for (int i = 0; i < 3000; i++) /* subnormal */
        check(from_bits(next_random(&s) & 0x800fffffffffffffULL));
}

static void test_powers_of_two(void **state)
{
    (void)state;
    powers_of_two_needing_16_up = 0;
    for (int k = -1074; k <= 1023; k++) {
        const double x = ldexp(1.0, k);
        check(x);
        check(-x);
        check(nextafter(x, 0));
        check(nextafter(x, INFINITY));
    }
    /* counted by an exhaustive search over the 2046 normal powers of two */
    assert_int_equal(powers_of_two_needing_16_up, 2 * 46);
    check(DBL_MAX);
    check(DBL_MIN);
    check(DBL_TRUE_MIN);
}

static void test_short_decimals(void **state)
{
    (void)state;
    static const char *const texts[] = {"0.1", "0.3", "1", "10", "1e15", "1e16", "1e17", "123456789012345",
                                        "1234567890123456", "9.999999999999999", "0.0001", "0.00001",
                                        "1e-5", "5e-324", "1.7976931348623157e308", "2.2250738585072014e-308",
                                        "4.35", "0.30000000000000004", "100000000000000000000", "1e23"};
    for (size_t k = 0; k < sizeof texts / sizeof texts[0]; k++)
        check(strtod(texts[k], NULL));
    check(0.1 + 0.2);
    uint64_t s = 12345;
    for (int i = 0; i < 5000; i++) { /* m 10^e with 1..17 digits */
        char t[64];
        const int digits = 1 + (int)(next_random(&s) % 17), e = (int)(next_random(&s) % 81) - 40;
        unsigned long long m = 0;
        for (int d = 0; d < digits; d++)
            m = 10 * m + next_random(&s) % 10;
        snprintf(t, sizeof t, "%llue%d", m, e);
        check(strtod(t, NULL));
    }
    for (int e = -320; e <= 308; e++) { /* near the powers of ten */
        char t[32];
        snprintf(t, sizeof t, "1e%d", e);
        const double x = strtod(t, NULL);
        check(x);
        check(nextafter(x, 0));
        check(nextafter(x, INFINITY));
    }
}

static void test_simulation_sizes(void **state)
{
    (void)state;
    uint64_t s = 777;
    for (int i = 0; i < 10000; i++) {
        const double u = (double)(next_random(&s) >> 11) / 9007199254740992.0;
        const double mag = pow(10.0, -25.0 + 33.0 * (double)(next_random(&s) >> 11) / 9007199254740992.0);
        check((2 * u - 1) * mag);
    }
    char buf[CSV_DOUBLE_SIZE];
    assert_string_equal(csv_double(buf, 0.0), "0");
    assert_string_equal(csv_double(buf, -0.0), "-0");
    assert_string_equal(csv_double(buf, NAN), "nan");
    assert_string_equal(csv_double(buf, INFINITY), "inf");
    assert_string_equal(csv_double(buf, -INFINITY), "-inf");
    assert_string_equal(csv_double(buf, 1.1), "1.1");
    assert_string_equal(csv_double(buf, 0.1 + 0.2), "0.30000000000000004");
    assert_string_equal(csv_double(buf, 1e15), "1e+15");
    assert_string_equal(csv_double(buf, -1.1942283175011923e-09), "-1.1942283175011923e-09");
    assert_string_equal(csv_double(buf, 5e-324), "5e-324");
}

#if defined(__GLIBC__) && (defined(__x86_64__) || defined(__i386__))
#include <fpu_control.h>
/* With the x87 precision control at 53 bits (as some libraries and emulators such as valgrind
   leave it), the fast path's extended-precision margins do not hold: the text must still be the
   shortest round trip (csv_double then takes its exact path). */
static void test_x87_at_double_precision(void **state)
{
    (void)state;
    fpu_control_t saved, cw;
    _FPU_GETCW(saved);
    cw = (fpu_control_t)((saved & ~_FPU_EXTENDED) | _FPU_DOUBLE);
    _FPU_SETCW(cw);
    uint64_t s = 4242;
    for (int i = 0; i < 3000; i++) {
        const double u = (double)(next_random(&s) >> 11) / 9007199254740992.0;
        const double mag = pow(10.0, -25.0 + 33.0 * (double)(next_random(&s) >> 11) / 9007199254740992.0);
        check((2 * u - 1) * mag);
    }
    _FPU_SETCW(saved);
}
#else
static void test_x87_at_double_precision(void **state) { skip(); }
#endif

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_bits),
        cmocka_unit_test(test_powers_of_two),
        cmocka_unit_test(test_short_decimals),
        cmocka_unit_test(test_simulation_sizes),
        cmocka_unit_test(test_x87_at_double_precision),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
