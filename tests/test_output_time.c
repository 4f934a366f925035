/*
 * rb_sim_output_time (src/dynamics/output_time.c) against its definition written out here: t
 * rounded to 15 significant digits by printf's %.15g and read back by strtod, kept when it moves
 * t by at most 1e-9 |step|. Compared bit for bit on the output grids k * step of many steps (and
 * the products' neighbours one ulp away), on exact decimal rounding ties (printf rounds them to
 * even), near powers of ten, on random doubles over the whole range, and on 0, -0, inf, nan.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rotbeam.h"

static double reference(double t, double step)
{
    char buf[40];
    if (!isfinite(t))
        return t;
    snprintf(buf, sizeof buf, "%.15g", t);
    const double r = strtod(buf, NULL);
    return fabs(r - t) <= 1e-9 * fabs(step) ? r : t;
}

static long mismatches;

static void check(double t, double step)
{
    const double got = rb_sim_output_time(t, step), want = reference(t, step);
    if (memcmp(&got, &want, sizeof got) != 0 && !(isnan(got) && isnan(want))) {
        if (mismatches++ < 10)
            print_error("t = %.17g step %.17g: got %.17g, expected %.17g\n", t, step, got, want);
    }
}

static double next_random(uint64_t *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) / 9007199254740992.0;
}

static void test_output_grids(void **state)
{
    (void)state;
    const double steps[] = {0.01, 0.1, 0.001, 0.005, 0.02, 1.0 / 3.0, 0.7, 1e-4, 2.5e-3, 0.0123, 1e-7, 1e-9,
                            5.0, 17.3, 1e3, 0.3, 1e-5, 0.05, 0.25, 3.14159, 1e-8, 2e-8, 123456.789};
    mismatches = 0;
    for (size_t i = 0; i < sizeof steps / sizeof *steps; i++)
        for (long k = 0; k <= 40000; k++) {
            const double t = (double)k * steps[i];
            check(t, steps[i]);
            check(nextafter(t, INFINITY), steps[i]);
            check(nextafter(t, -INFINITY), steps[i]);
            check(-t, steps[i]);
        }
    assert_int_equal(mismatches, 0);
}

static void test_ties_and_powers_of_ten(void **state)
{
    (void)state;
    mismatches = 0;
    uint64_t s = 7;
    /* m + 1/2 with 15-digit m: exact in binary, an exact decimal tie at 15 digits; scaled by 2^-j
       (exact) the tie moves to other decimal exponents */
    for (int n = 0; n < 20000; n++) {
        const double m = floor(1e14 + 9e14 * next_random(&s));
        for (int j = 0; j <= 60; j += 3) {
            const double t = ldexp(m + 0.5, -j);
            check(t, 1.0);
            check(t, t);
            check(nextafter(t, 0), t);
        }
    }
    for (int e = -320; e <= 308; e++) { /* near powers of ten */
        const double p = pow(10.0, e);
        for (int u = -3; u <= 3; u++) {
            double t = p;
            for (int i = 0; i < (u < 0 ? -u : u); i++)
                t = nextafter(t, u < 0 ? 0 : INFINITY);
            check(t, 1.0);
            check(t, t);
            check(t * (1 + 1e-15), t);
            check(t * (1 - 1e-15), t);
        }
    }
    assert_int_equal(mismatches, 0);
}

static void test_random_doubles(void **state)
{
    (void)state;
    mismatches = 0;
    uint64_t s = 42;
    for (int n = 0; n < 300000; n++) {
        uint64_t bits = 0;
        for (int b = 0; b < 4; b++)
            bits = bits << 16 ^ (uint64_t)(next_random(&s) * 65536.0);
        double t;
        memcpy(&t, &bits, sizeof t);
        check(t, 1.0);
        check(t, fabs(t));
        const double u = ldexp(next_random(&s), (int)(next_random(&s) * 90) - 40); /* 1e-12 .. 1e15 */
        check(u, 1.0);
        check(u, u);
        check(u, u * 1e-6);
    }
    const double special[] = {0.0, -0.0, INFINITY, -INFINITY, NAN, DBL_MIN, DBL_MAX, DBL_TRUE_MIN, 1e-8, 1e15};
    for (size_t i = 0; i < sizeof special / sizeof *special; i++) {
        check(special[i], 1.0);
        check(special[i], 0.0);
    }
    assert_int_equal(mismatches, 0);
    const double z = rb_sim_output_time(-0.0, 0.1);
    assert_true(z == 0 && signbit(z)); /* -0 stays -0, as printf's "-0" reads back */
    assert_true(rb_sim_output_time(3 * 0.1, 0.1) == 0.3);
    assert_true(3 * 0.1 != 0.3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_output_grids),
        cmocka_unit_test(test_ties_and_powers_of_ten),
        cmocka_unit_test(test_random_doubles),
    };
    return cmocka_run_group_tests_name("output_time", tests, NULL, NULL);
}
