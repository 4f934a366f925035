/*
 * bench_freqresp: rb_freqresp_eval (complex band LU + hub Schur complement per frequency)
 * against a dense complex solve (LAPACKE_zgesv of the N x N pencil A + j w B - w^2 M from
 * rb_linear) at the same sizes: the full model of Table 1 at 1 rad/s with PPF patch node,
 * n = 20, 200, 400 elements (finer meshes are refused: round-off, fe/roundoff.h), 1000 log-spaced frequencies 0.1 .. 1000 rad/s. The dense solve is
 * timed on a subset of the frequencies and scaled to 1000 (marked "est."). Prints the wall times,
 * their ratio and the largest difference of the two results relative to the path's largest
 * magnitude. Run with OPENBLAS_NUM_THREADS=1 for a like-for-like comparison.
 * Usage: bench_freqresp [--quick]   (quick: n = 20 and 200 only)
 */
#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "control/linear.h"
#include "rotbeam.h"

#define NF 1000

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* dense G(jw) of the tip deflection and hub angle outputs for both inputs; returns seconds */
static double dense(const rb_linear *l, const double *w, int nf, double complex *G)
{
    const int N = l->N, tip = l->d->ov + l->d->nv - 2, oa = l->d->oa;
    const int patch = rb_fe_node_at(l->fe, l->o.control.ppf_patch_length), itp = l->d->ov + 2 * (patch - 1) + 1;
    double complex *Z = malloc(sizeof *Z * (size_t)N * N), *X = malloc(sizeof *X * (size_t)N * 2);
    lapack_int *piv = malloc(sizeof *piv * (size_t)N);
    const double t0 = now();
    for (int k = 0; k < nf; k++) {
        for (size_t i = 0; i < (size_t)N * N; i++) Z[i] = l->A[i] + I * w[k] * l->B[i] - w[k] * w[k] * l->M[i];
        memset(X, 0, sizeof *X * (size_t)N * 2);
        X[oa * 2 + 0] = 1.0;
        X[itp * 2 + 1] = 1.0;
        if (LAPACKE_zgesv(LAPACK_ROW_MAJOR, N, 2, Z, N, piv, X, 2) != 0) fprintf(stderr, "zgesv failed\n");
        for (int i = 0; i < 2; i++) {
            G[k * 4 + 0 * 2 + i] = X[tip * 2 + i];
            G[k * 4 + 1 * 2 + i] = X[oa * 2 + i];
        }
    }
    const double t = now() - t0;
    free(Z);
    free(X);
    free(piv);
    return t;
}

int main(int argc, char **argv)
{
    const int quick = argc > 1 && strcmp(argv[1], "--quick") == 0;
    const int sizes[] = {20, 200, 400};
    const int nsizes = quick ? 2 : 3;
    double w[NF];
    for (int k = 0; k < NF; k++) w[k] = 0.1 * pow(1e4, (double)k / (NF - 1));
    printf("freqresp: full model, Table 1, 1 rad/s, open loop, %d frequencies 0.1..1000 rad/s, 2 inputs\n", NF);
    printf("%8s %6s %12s %14s %14s %9s %12s\n", "elements", "N", "band [s]", "dense [s]", "dense/band", "dense n",
           "max rel diff");
    for (int s = 0; s < nsizes; s++) {
        rb_params p;
        rb_params_default(&p);
        p.elements = sizes[s];
        rb_sim_options o;
        rb_sim_options_default(&o);
        o.speed = 1.0;
        rb_error err = {0};
        rb_freqresp *f = NULL;
        double *re = malloc(sizeof *re * NF * 8), *im = malloc(sizeof *im * NF * 8);
        double t0 = now();
        rb_analysis_options ao;
        rb_sim_options_analysis(&o, &ao);
        if (rb_freqresp_create(&p, &ao, RB_LOOP_OPEN, &f, &err) != RB_OK ||
            rb_freqresp_eval(f, NF, w, re, im, NULL, NULL, NULL, &err) != RB_OK) {
            fprintf(stderr, "freqresp: %s\n", err.message);
            return 1;
        }
        const double tband = now() - t0;
        /* the dense reference with the same open-loop options (hub free under the torque) */
        rb_sim_options lo = o;
        lo.profile = RB_MOTION_TORQUE;
        p.mesh_node = o.control.ppf_patch_length;
        rb_linear *l = NULL;
        if (rb_linear_create(&p, &lo, &l, &err) != RB_OK) {
            fprintf(stderr, "linear: %s\n", err.message);
            return 1;
        }
        const int nd = sizes[s] >= 400 ? 50 : sizes[s] >= 200 ? 100 : NF; /* dense frequencies timed */
        double complex *G = malloc(sizeof *G * NF * 4);
        int *pick = malloc(sizeof *pick * nd);
        double wd[NF];
        for (int k = 0; k < nd; k++) {
            pick[k] = (int)((long)k * (NF - 1) / (nd > 1 ? nd - 1 : 1));
            wd[k] = w[pick[k]];
        }
        const double tdense = dense(l, wd, nd, G) * NF / nd;
        double diff = 0.0;
        for (int oo = 0; oo < 2; oo++)
            for (int i = 0; i < 2; i++) {
                double scale = 0, e = 0;
                const int out = oo == 0 ? 0 : 3;
                for (int k = 0; k < nd; k++) {
                    const size_t at = ((size_t)pick[k] * 4 + out) * 2 + i;
                    const double complex b = re[at] + I * im[at], d = G[k * 4 + oo * 2 + i];
                    if (cabs(d) > scale) scale = cabs(d);
                    if (cabs(b - d) > e) e = cabs(b - d);
                }
                if (e / scale > diff) diff = e / scale;
            }
        printf("%8d %6d %12.4f %10.3f%s %14.0f %9d %12.2e\n", sizes[s], rb_freqresp_state_count(f) / 2, tband,
               tdense, nd < NF ? " est" : "    ", tdense / tband, nd, diff);
        fflush(stdout);
        rb_linear_destroy(l);
        rb_freqresp_destroy(f);
        free(re);
        free(im);
        free(G);
        free(pick);
    }
    return 0;
}
