/*
 * Free hub, simplified model, linearised about a steady spin W (Eqs. 47-48):
 *   [J   c^T] [alpha'']   [0  0 ] [alpha]
 *   [c   Mv ] [v''    ] + [0  K_W] [v    ] = 0,     J = I_h + I_b,  c = Cv^T.
 * The hub angle is cyclic; eliminating it leaves K_W v = mu (Mv - c c^T / J) v, a rank-one
 * reduction of the clamped mass. Its eigenvalues solve the secular equation
 *   h(mu) = 1 + (mu / J) c^T (K_W - mu Mv)^{-1} c = 0,
 * h is increasing between consecutive clamped eigenvalues lambda_k < lambda_{k+1} and goes from
 * -inf to +inf there, so free eigenvalue k lies in (lambda_k, lambda_{k+1}); h(0) = 1 removes the
 * rigid-body mode. Each evaluation is one band LU: O(n). The mode shape is
 * v = (K_W - mu Mv)^{-1} c, alpha = -c^T v / J.
 */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "modal/modal_internal.h"

typedef struct secular {
    const rb_fe *fe;
    const rb_band *Kw;
    double J;
    double *gb, *x;
    lapack_int *ipiv;
} secular;

/* h(mu); x receives (K - mu M)^{-1} c. Returns NAN when the matrix is exactly singular. */
static double secular_eval(secular *s, double mu)
{
    const int n = s->Kw->n, kd = s->Kw->kd;
    rb_band_to_general(s->Kw, mu, s->fe->Mv, s->gb);
    if (LAPACKE_dgbtrf(LAPACK_COL_MAJOR, n, n, kd, kd, s->gb, 3 * kd + 1, s->ipiv) != 0) return NAN;
    memcpy(s->x, s->fe->Cv, (size_t)n * sizeof *s->x);
    if (LAPACKE_dgbtrs(LAPACK_COL_MAJOR, 'N', n, kd, kd, 1, s->gb, 3 * kd + 1, s->ipiv, s->x, n) != 0)
        return NAN;
    double ctx = 0.0;
    for (int i = 0; i < n; i++) ctx += s->fe->Cv[i] * s->x[i];
    return 1.0 + mu / s->J * ctx;
}

/* Root of the increasing function h on (lo, hi) with h(lo) < 0 < h(hi): Illinois + bisection. */
static double secular_root(secular *s, double lo, double hlo, double hi, double hhi)
{
    int side = 0;
    for (int it = 0; it < 200; it++) {
        double mid = (hi - lo) / hi < 1e-3 || !isfinite(hlo) || !isfinite(hhi)
                         ? 0.5 * (lo + hi)
                         : lo - hlo * (hi - lo) / (hhi - hlo);
        if (!(mid > lo && mid < hi)) mid = 0.5 * (lo + hi);
        if (it % 4 == 3) mid = 0.5 * (lo + hi); /* guarantees the bracket shrinks */
        const double h = secular_eval(s, mid);
        if (isnan(h)) return mid; /* exactly singular: mid is an eigenvalue of the clamped problem */
        if (h < 0) {
            lo = mid;
            hlo = h;
            if (side == -1) hhi *= 0.5;
            side = -1;
        } else {
            hi = mid;
            hhi = h;
            if (side == 1) hlo *= 0.5;
            side = 1;
        }
        if (hi - lo <= 4e-16 * hi) break;
    }
    return 0.5 * (lo + hi);
}

/*
 * The computed clamped eigenvalues are accurate to about eps * lambda_max only, so the true
 * pole may sit on either side of lam*(1 + tiny). Step away from the pole geometrically until
 * h < 0 (just right of the pole) or until the step reaches 1e-8 relative (then the mode is
 * decoupled from the hub to that accuracy).
 */
static int bracket_low(secular *s, double lam, double top, double *lo, double *hlo)
{
    for (double d = 1e-13; d <= 1e-8 * 1.0001; d *= 10.0) {
        const double x = lam * (1.0 + d);
        if (!(x < top)) break;
        const double h = secular_eval(s, x);
        if (h < 0.0) {
            *lo = x;
            *hlo = h;
            return 1;
        }
    }
    return 0;
}

/* Upper end of the bracket: below the next pole with h > 0 (or a doubling search past the last). */
static int bracket_high(secular *s, double lo, double top, double *hi, double *hhi)
{
    if (isinf(top)) {
        double x = 2.0 * lo, h;
        while (!((h = secular_eval(s, x)) > 0.0) && x < 1e300) x *= 2.0;
        *hi = x;
        *hhi = h;
        return h > 0.0;
    }
    for (double d = 1e-13; d <= 0.5; d *= 10.0) {
        const double x = top * (1.0 - d);
        if (!(x > lo)) break;
        const double h = secular_eval(s, x);
        if (h > 0.0) {
            *hi = x;
            *hhi = h;
            return 1;
        }
        *hi = x;
    }
    return 0;
}

rb_status rb_modal_free_hub(const rb_fe *fe, const rb_band *Kw, int count, double *omega,
                            double complex *shapes, rb_subspace *warm, rb_error *err)
{
    const int n = fe->nv;
    if (count < 1 || count > n)
        return rb_error_set(err, RB_ERR_RANGE, "%d modes requested, the free-hub model has %d", count, n);
    const int nc = count + 1 <= n ? count + 1 : n; /* clamped eigenvalues used as brackets */
    rb_status st = RB_OK;
    secular s = {fe, Kw, fe->Ih + fe->Ib, NULL, NULL, NULL};
    double *lam = malloc((size_t)nc * sizeof *lam);
    double *cvec = shapes ? malloc((size_t)nc * (size_t)n * sizeof *cvec) : NULL;
    s.gb = malloc((size_t)(3 * Kw->kd + 1) * (size_t)n * sizeof *s.gb);
    s.x = malloc((size_t)n * sizeof *s.x);
    s.ipiv = malloc((size_t)n * sizeof *s.ipiv);
    if (!lam || (shapes && !cvec) || !s.gb || !s.x || !s.ipiv) {
        st = rb_error_set(err, RB_ERR_NOMEM, "out of memory (free-hub modes, order %d)", n);
        goto done;
    }
    st = rb_band_eigen_lowest(Kw, fe->Mv, nc, lam, cvec, warm, err);
    if (st != RB_OK) goto done;

    for (int k = 0; k < count; k++) {
        const double top = k + 1 < nc ? lam[k + 1] : INFINITY;
        double lo = 0.0, hlo = 0.0, hi = 0.0, hhi = 0.0, mu;
        int decoupled = !bracket_low(&s, lam[k], top, &lo, &hlo);
        if (decoupled) {
            mu = lam[k]; /* c (numerically) orthogonal to clamped mode k: the mode ignores the hub */
        } else if (!bracket_high(&s, lo, top, &hi, &hhi)) {
            mu = hi; /* root squeezed against the next pole, within the clamped eigenvalue accuracy */
        } else {
            mu = secular_root(&s, lo, hlo, hi, hhi);
        }
        omega[k] = sqrt(mu);
        if (shapes) {
            double complex *phi = shapes + (size_t)k * (size_t)(n + 1);
            double alpha;
            if (decoupled) {
                for (int i = 0; i < n; i++) phi[i] = cvec[(size_t)k * n + i];
                alpha = 0.0;
            } else {
                (void)secular_eval(&s, mu);
                double ctx = 0.0;
                for (int i = 0; i < n; i++) ctx += fe->Cv[i] * s.x[i];
                alpha = -ctx / s.J;
                for (int i = 0; i < n; i++) phi[i] = s.x[i];
            }
            /* normalise with the full mass: v^T Mv v + 2 alpha c^T v + J alpha^2 = 1 */
            double mvv, cv = 0.0;
            for (int i = 0; i < n; i++) s.x[i] = creal(phi[i]);
            mvv = rb_band_dot(fe->Mv, s.x, s.x);
            for (int i = 0; i < n; i++) cv += fe->Cv[i] * s.x[i];
            double m = mvv + 2.0 * alpha * cv + s.J * alpha * alpha;
            double scale = m > 0 ? 1.0 / sqrt(m) : 1.0;
            int imax = 0;
            for (int i = 1; i < n; i++)
                if (fabs(s.x[i]) > fabs(s.x[imax])) imax = i;
            if (s.x[imax] < 0) scale = -scale;
            for (int i = 0; i < n; i++) phi[i] = scale * s.x[i];
            phi[n] = scale * alpha;
        }
    }
done:
    free(lam);
    free(cvec);
    free(s.gb);
    free(s.x);
    free(s.ipiv);
    return st;
}
