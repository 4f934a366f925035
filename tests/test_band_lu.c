/*
 * The written-out band LU (src/linalg/band_lu.c) against LAPACK's dgbtrf / zgbtrf on matrices
 * that need pivoting (not diagonally dominant): the same pivots, the same factors to round-off,
 * the same info on an exactly singular matrix, and solutions (rb_gb_lu_solve) against a dense
 * solve of the same system. Shapes: the beam's kd = 3 and 5, kd = 0, and n below kd.
 */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>
#include <lapacke.h>

#include "linalg/band_lu.h"
#include "linalg/bordered.h"
#include "linalg/bordered_complex.h"

/* deterministic uniform numbers in (-1, 1) */
static double uniform(uint64_t *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) / 4503599627370496.0 - 1.0;
}

static const int shapes[][2] = {{1, 0}, {7, 0}, {1, 5}, {2, 5}, {4, 5}, {9, 3}, {23, 3}, {48, 5}, {61, 5}, {40, 8}};
enum { NSHAPES = sizeof shapes / sizeof shapes[0] };

/* band entries of A (row-major dense n x n) random, the rest zero; storage with ldab = 3 kd + 1 */
static void fill_real(int n, int kd, uint64_t *s, double *A, double *ab)
{
    const int ld = 3 * kd + 1;
    memset(ab, 0, sizeof(double) * (size_t)ld * (size_t)n);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            const double v = abs(i - j) <= kd ? uniform(s) : 0.0;
            A[i * n + j] = v;
            if (abs(i - j) <= kd) ab[2 * kd + i - j + j * ld] = v;
        }
}

static void test_real_against_dgbtrf(void **state)
{
    (void)state;
    uint64_t s = 12345;
    int pivoted = 0;
    for (int k = 0; k < NSHAPES; k++) {
        const int n = shapes[k][0], kd = shapes[k][1], ld = 3 * kd + 1;
        double *A = malloc(sizeof(double) * (size_t)n * n), *ab = malloc(sizeof(double) * (size_t)ld * n),
               *ref = malloc(sizeof(double) * (size_t)ld * n), x[64], b[64];
        lapack_int ip[64], ipref[64], info = 0, nn = n, kk = kd, ll = ld;
        fill_real(n, kd, &s, A, ab);
        memcpy(ref, ab, sizeof(double) * (size_t)ld * n);
        LAPACK_dgbtrf(&nn, &nn, &kk, &kk, ref, &ll, ipref, &info);
        assert_int_equal(info, 0);
        assert_int_equal(rb_gb_lu_factor(n, kd, ab, ld, ip), 0);
        for (int j = 0; j < n; j++) {
            assert_int_equal(ip[j], ipref[j]);
            pivoted += ip[j] != j + 1;
        }
        for (int i = 0; i < ld * n; i++) assert_true(fabs(ab[i] - ref[i]) <= 1e-13 * (1.0 + fabs(ref[i])));
        for (int i = 0; i < n; i++) x[i] = b[i] = uniform(&s);
        rb_gb_lu_solve(n, kd, ab, ld, ip, x);
        assert_int_equal(LAPACKE_dgesv(LAPACK_ROW_MAJOR, n, 1, A, n, ip, b, 1), 0);
        for (int i = 0; i < n; i++) assert_true(fabs(x[i] - b[i]) <= 1e-10 * (1.0 + fabs(b[i])));
        free(A), free(ab), free(ref);
    }
    assert_true(pivoted > 20); /* the row interchanges were exercised */
}

static void test_complex_against_zgbtrf(void **state)
{
    (void)state;
    uint64_t s = 777;
    int pivoted = 0;
    for (int k = 0; k < NSHAPES; k++) {
        const int n = shapes[k][0], kd = shapes[k][1], ld = 3 * kd + 1;
        double complex *A = calloc((size_t)n * n, sizeof *A), *ab = calloc((size_t)ld * n, sizeof *ab),
                       *ref = malloc(sizeof *ref * (size_t)ld * n), x[64], b[64];
        lapack_int ip[64], ipref[64], info = 0, nn = n, kk = kd, ll = ld;
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++)
                if (abs(i - j) <= kd) {
                    /* |re| + |im| and |z| order the candidates differently often enough */
                    const double complex v = uniform(&s) + I * uniform(&s);
                    A[i * n + j] = v;
                    ab[2 * kd + i - j + j * ld] = v;
                }
        memcpy(ref, ab, sizeof *ref * (size_t)ld * n);
        LAPACK_zgbtrf(&nn, &nn, &kk, &kk, ref, &ll, ipref, &info);
        assert_int_equal(info, 0);
        assert_int_equal(rb_zgb_lu_factor(n, kd, ab, ld, ip), 0);
        for (int j = 0; j < n; j++) {
            assert_int_equal(ip[j], ipref[j]);
            pivoted += ip[j] != j + 1;
        }
        for (int i = 0; i < ld * n; i++) assert_true(cabs(ab[i] - ref[i]) <= 1e-13 * (1.0 + cabs(ref[i])));
        for (int i = 0; i < n; i++) x[i] = b[i] = uniform(&s) + I * uniform(&s);
        rb_zgb_lu_solve(n, kd, ab, ld, ip, x);
        assert_int_equal(LAPACKE_zgesv(LAPACK_ROW_MAJOR, n, 1, A, n, ip, b, 1), 0);
        for (int i = 0; i < n; i++) assert_true(cabs(x[i] - b[i]) <= 1e-10 * (1.0 + cabs(b[i])));
        free(A), free(ab), free(ref);
    }
    assert_true(pivoted > 20);
}

/* an exactly zero column: the info of LAPACK (first zero pivot, 1-based), factorization completed */
static void test_singular_info(void **state)
{
    (void)state;
    uint64_t s = 99;
    const int n = 20, kd = 3, ld = 3 * kd + 1;
    double A[400], ab[200], ref[200];
    lapack_int ip[20], ipref[20], info = 0, nn = n, kk = kd, ll = ld;
    for (int zero = 0; zero < n; zero += 7) {
        fill_real(n, kd, &s, A, ab);
        for (int i = 0; i < ld; i++) ab[i + zero * ld] = 0.0;
        memcpy(ref, ab, sizeof ab);
        LAPACK_dgbtrf(&nn, &nn, &kk, &kk, ref, &ll, ipref, &info);
        assert_true(info > 0);
        assert_int_equal(rb_gb_lu_factor(n, kd, ab, ld, ip), info);
        for (int j = 0; j < n; j++) assert_int_equal(ip[j], ipref[j]);
        for (int i = 0; i < ld * n; i++) assert_true(fabs(ab[i] - ref[i]) <= 1e-13 * (1.0 + fabs(ref[i])));
    }
    double complex z[10] = {0};
    lapack_int iz[1];
    assert_int_equal(rb_zgb_lu_factor(1, 3, z, 10, iz), 1);
}

static void test_bad_arguments(void **state)
{
    (void)state;
    double ab[16] = {0};
    double complex z[16] = {0};
    lapack_int ip[4];
    assert_int_equal(rb_gb_lu_factor(4, 1, NULL, 4, ip), -1);
    assert_int_equal(rb_gb_lu_factor(4, 1, ab, 4, NULL), -1);
    assert_int_equal(rb_gb_lu_factor(4, 1, ab, 3, ip), -1); /* ldab < 3 kd + 1 */
    assert_int_equal(rb_gb_lu_factor(-1, 1, ab, 4, ip), -1);
    assert_int_equal(rb_zgb_lu_factor(4, 1, NULL, 4, ip), -1);
    assert_int_equal(rb_zgb_lu_factor(4, 1, z, 3, ip), -1);
    assert_int_equal(rb_gb_lu_factor(0, 1, ab, 4, ip), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_real_against_dgbtrf),
        cmocka_unit_test(test_complex_against_zgbtrf),
        cmocka_unit_test(test_singular_info),
        cmocka_unit_test(test_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
