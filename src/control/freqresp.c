/*
 * Frequency response of the linearised plant, open loop or closed by the ideal PPF/MEF
 * controllers, on the band structure (no dense matrix anywhere).
 *
 * About the steady spin the residual of src/dynamics is linear in the deviations:
 *     A q + B w + M a = E u,     A, B, M = dR/dq, dR/dw, dR/da (bordered band, jacobian.c),
 * u = (hub torque, piezo moment at the patch end), both entering R with -1 (equations.c), so E
 * has +1 in the hub row and in the theta(l_p) row. With q = Q e^{j w t}:
 *     (A + j w B - w^2 M) Q = E U,      Y = (C_q + j w C_w - w^2 C_a) Q + D U,
 * one complex bordered band LU (linalg/bordered_complex.c) and one two-column solve per frequency.
 * Outputs: tip deflection v(L), piezo sensor theta(l_p), root torque S0 R - M0 (affine in q, w, a
 * through the reactions of root_forces.c, plus +1 per unit external piezo moment whose root end
 * the clamp takes), hub angle alpha. The hub is always free: open loop it is driven by the
 * torque input only (as rb_plant_create); closed, the MEF law (when on) adds its torque.
 *
 * omega = 0 with a free hub: A is singular (the hub angle does not appear in R: its column of A
 * is zero). When the hub angle enters neither A nor B (its border column and corner are zero in
 * both: every model at rest, the simplified and linear models at any speed), the unknown alpha
 * is replaced by the hub acceleration gamma = -w^2 alpha, whose column is M's: the limit system
 *     [A_bb  M_bh; A_hb  M_hh] [Q_b; gamma] = E U
 * gives the exact DC values of the beam outputs (and of the root torque through gamma); the hub
 * angle -gamma / w^2 is infinite (a double integrator) when gamma != 0, and not determined by
 * this expansion when gamma = 0 (reported as NaN and counted in *undetermined).
 */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "control/freqresp_sampled.h"
#include "core/error.h"
#include "fe/roundoff.h"
#include "dynamics/dynamics.h"
#include "linalg/bordered_complex.h"

#define NU 2
#define NY 4

static const char *const in_names[NU] = {"hub_torque", "piezo_moment"};
static const char *const out_names[NY] = {"tip_deflection", "piezo_sensor", "root_torque", "hub_angle"};

struct rb_freqresp {
    rb_params p;
    rb_sim_options o;
    rb_loop loop;
    rb_fe *fe;
    rb_dyn *d;
    int nb, nt;           /* band order, band + border */
    rb_bordered *S[3];    /* dR/dq, dR/dw, dR/da */
    double *E;            /* NU x nt */
    double *C[3];         /* NY x nt each: coefficients of Q, jw Q, -w^2 Q */
    double D[NY * NU];
    double wref;          /* sqrt(EI / (rho A L^4)) [rad/s] */
    rb_sampled_fr *sfr;   /* the digital closed loop (control.sample_time > 0), else NULL */
};

const char *rb_freqresp_input_name(int i) { return i >= 0 && i < NU ? in_names[i] : NULL; }
const char *rb_freqresp_output_name(int i) { return i >= 0 && i < NY ? out_names[i] : NULL; }
int rb_freqresp_input_count(void) { return NU; }
int rb_freqresp_output_count(void) { return NY; }

static int index_of(const char *const *names, int n, const char *name)
{
    for (int i = 0; name && i < n; i++)
        if (strcmp(names[i], name) == 0) return i;
    return -1;
}
int rb_freqresp_input_index(const char *name) { return index_of(in_names, NU, name); }
int rb_freqresp_output_index(const char *name) { return index_of(out_names, NY, name); }

const char *rb_loop_name(rb_loop l) { return l == RB_LOOP_OPEN ? "open" : l == RB_LOOP_CLOSED ? "closed" : NULL; }

void rb_freqresp_destroy(rb_freqresp *f)
{
    if (!f) return;
    for (int k = 0; k < 3; k++) {
        rb_bordered_destroy(f->S[k]);
        free(f->C[k]);
    }
    free(f->E);
    rb_sampled_fr_destroy(f->sfr);
    rb_dyn_destroy(f->d);
    rb_fe_destroy(f->fe);
    free(f);
}

/* the options of the linearisation: hub free, steady spin at o->speed, ideal controllers */
static rb_status loop_options(const rb_sim_options *o, rb_loop loop, rb_sim_options *lo, rb_error *err)
{
    *lo = *o;
    if (loop == RB_LOOP_OPEN) {
        lo->control.ppf_enabled = 0;
        lo->control.mef_enabled = 0;
    } else if (!o->control.ppf_enabled && !o->control.mef_enabled) {
        return rb_error_set(err, RB_ERR_INVALID,
                            "closed loop: no controller is on (ppf.enabled and mef.enabled are false), so the "
                            "closed loop would be the open loop");
    }
    /* MEF frees the hub and takes its reference motion at constant speed; without MEF the hub is
       free under the (zero) torque input */
    lo->profile = lo->control.mef_enabled && o->profile != RB_MOTION_TORQUE ? RB_MOTION_CONSTANT : RB_MOTION_TORQUE;
    lo->torque_t = NULL;
    lo->torque_v = NULL;
    lo->torque_n = 0;
    lo->torque = 0.0;
    lo->tip_deflection = 0.0;
    lo->control.sample_time = 0.0;
    lo->control.delay = 0.0;
    return rb_sim_options_check(lo, err);
}

/* output coefficients: picks, the root torque by unit perturbations (exact: the reactions are at
   most bilinear in one variable at a time about the steady state, see plant.c) */
static void output_rows(rb_freqresp *f, const double *q0, const double *w0, double *q, double *w, double *a)
{
    const rb_dyn *d = f->d;
    const int N = d->N, nt = f->nt;
    const int patch = rb_fe_node_at(f->fe, f->o.control.ppf_patch_length), itp = d->ov + 2 * (patch - 1) + 1;
    f->C[0][0 * nt + d->band_of[d->ov + d->nv - 2]] = 1.0;
    f->C[0][1 * nt + d->band_of[itp]] = 1.0;
    f->C[0][3 * nt + f->nb] = 1.0;
    f->E[0 * nt + f->nb] = 1.0;
    f->E[1 * nt + d->band_of[itp]] = 1.0;
    memcpy(q, q0, (size_t)N * sizeof *q);
    memcpy(w, w0, (size_t)N * sizeof *w);
    memset(a, 0, (size_t)N * sizeof *a);
    double S0, M0;
    rb_dyn_root_forces(d, 0.0, q, w, a, NULL, &S0, &M0);
    const double base = S0 * f->fe->R - M0;
    for (int kind = 0; kind < 3; kind++)
        for (int j = 0; j < N; j++) {
            double *z = kind == 0 ? q : kind == 1 ? w : a;
            const double keep = z[j];
            z[j] = keep + 1.0;
            rb_dyn_root_forces(d, 0.0, q, w, a, NULL, &S0, &M0);
            z[j] = keep;
            const int bj = d->has_hub && j == d->oa ? f->nb : d->band_of[j];
            f->C[kind][2 * nt + bj] = S0 * f->fe->R - M0 - base;
        }
    f->D[2 * NU + 1] = 1.0;
    /* the MEF measures the root torque, so it sees the root end of the external piezo moment too:
       tau = ... - g3 m, entering the hub row with -1 */
    if (d->mef) f->E[1 * nt + f->nb] = -f->o.control.mef_g3;
}

rb_status rb_freqresp_create(const rb_params *p, const rb_sim_options *o, rb_loop loop, rb_freqresp **out,
                             rb_error *err)
{
    if (out) *out = NULL;
    if (!p || !o || !out) return rb_error_set(err, RB_ERR_INVALID, "rb_freqresp_create: NULL argument");
    if (loop != RB_LOOP_OPEN && loop != RB_LOOP_CLOSED)
        return rb_error_set(err, RB_ERR_INVALID, "rb_freqresp_create: loop must be open or closed");
    rb_freqresp *f = calloc(1, sizeof *f);
    if (!f) return rb_error_set(err, RB_ERR_NOMEM, "out of memory");
    f->loop = loop;
    f->p = *p;
    rb_status st = loop_options(o, loop, &f->o, err);
    if (st == RB_OK) st = rb_params_check(p, err);
    const double lp = o->control.ppf_patch_length;
    if (st == RB_OK && !(lp > 0 && lp < p->beam.length))
        st = rb_error_set(err, RB_ERR_RANGE, "ppf.patch_length = %g m: accepted 0 < l_p < beam.length = %g m", lp,
                          p->beam.length);
    f->p.mesh_node = lp;
    if (st == RB_OK) st = rb_fe_create(&f->p, &f->fe, err);
    if (st == RB_OK) st = rb_fe_roundoff_check(&f->p, f->fe, RB_ROUNDOFF_TOL_ASSEMBLED, "the frequency response",
                                                  "the limit for analyses with the assembled matrices", err);
    if (st == RB_OK) st = rb_dyn_create(f->fe, &f->o, &f->d, err);
    if (st != RB_OK) {
        rb_freqresp_destroy(f);
        return st;
    }
    const rb_dyn *d = f->d;
    const int N = d->N;
    f->nb = d->nb;
    f->nt = d->nb + d->has_hub;
    f->wref = 1.0 / rb_params_time_scale(p);
    double *q = malloc((size_t)N * sizeof *q), *w = malloc((size_t)N * sizeof *w), *a = malloc((size_t)N * sizeof *a);
    double *q0 = malloc((size_t)N * sizeof *q0), *w0 = malloc((size_t)N * sizeof *w0);
    f->E = calloc((size_t)NU * f->nt, sizeof *f->E);
    for (int k = 0; k < 3; k++) {
        f->S[k] = rb_bordered_create(d->nb, d->kd, d->has_hub);
        f->C[k] = calloc((size_t)NY * f->nt, sizeof *f->C[k]);
    }
    rb_dyn_work *ws = rb_dyn_work_create(d);
    if (!q || !w || !a || !q0 || !w0 || !ws || !f->E || !f->S[0] || !f->S[1] || !f->S[2] || !f->C[0] || !f->C[1] ||
        !f->C[2]) {
        st = rb_error_set(err, RB_ERR_NOMEM, "out of memory (frequency response, %d DOFs)", N);
        goto done;
    }
    st = rb_dyn_initial_state(d, q0, w0, a, err);
    if (st != RB_OK) goto done;
    memset(a, 0, (size_t)N * sizeof *a); /* the steady state has no accelerations */
    for (int k = 0; k < 3; k++)
        rb_dyn_partials(d, 0.0, q0, w0, a, k == 0, k == 1, k == 2, f->S[k], ws);
    output_rows(f, q0, w0, q, w, a);
    if (loop == RB_LOOP_CLOSED && o->control.sample_time > 0) /* the digital loop (freqresp_sampled.c) */
        st = rb_sampled_fr_create(p, o, &f->sfr, err);
done:
    free(q);
    free(w);
    free(a);
    free(q0);
    free(w0);
    rb_dyn_work_destroy(ws);
    if (st != RB_OK) {
        rb_freqresp_destroy(f);
        return st;
    }
    *out = f;
    return RB_OK;
}

rb_loop rb_freqresp_loop(const rb_freqresp *f) { return f ? f->loop : RB_LOOP_OPEN; }
int rb_freqresp_state_count(const rb_freqresp *f) { return f ? 2 * f->d->N : 0; }

/* Y (NY x NU) from the solution X (nt x NU, column-major) at s = j w; s2 = s^2 */
static void outputs(const rb_freqresp *f, const double complex *X, double complex s, double complex s2,
                    double complex *Y)
{
    const int nt = f->nt;
    for (int o = 0; o < NY; o++)
        for (int i = 0; i < NU; i++) {
            double complex y = f->D[o * NU + i];
            const double *c0 = f->C[0] + (size_t)o * nt, *c1 = f->C[1] + (size_t)o * nt, *c2 = f->C[2] + (size_t)o * nt;
            const double complex *x = X + (size_t)i * nt;
            for (int j = 0; j < nt; j++)
                if (c0[j] != 0.0 || c1[j] != 0.0 || c2[j] != 0.0) y += (c0[j] + s * c1[j] + s2 * c2[j]) * x[j];
            Y[o * NU + i] = y;
        }
}

static void load_rhs(const rb_freqresp *f, double complex *X)
{
    for (size_t k = 0; k < (size_t)NU * f->nt; k++) X[k] = f->E[k];
}

/* the hub angle enters neither A nor B */
static int hub_angle_absent(const rb_freqresp *f)
{
    if (!f->d->has_hub) return 0;
    for (int k = 0; k < 2; k++) {
        if (f->S[k]->corner != 0.0) return 0;
        for (int i = 0; i < f->nb; i++)
            if (f->S[k]->col[i] != 0.0) return 0;
    }
    return 1;
}

/* the border row of S[k] is zero (the hub equation has no beam terms in it) */
static int border_row_zero(const rb_bordered *S)
{
    for (int i = 0; i < S->nb; i++)
        if (S->row[i] != 0.0) return 0;
    return 1;
}

/* omega = 0 with a singular A: the limit system in (Q_b, gamma); see the file comment */
static rb_status dc_limit(const rb_freqresp *f, rb_zbordered *Z, double complex *X, double complex *Y,
                          int *undetermined, rb_error *err)
{
    if (!hub_angle_absent(f))
        return rb_error_set(err, RB_ERR_UNSUPPORTED,
                            "frequency 0: the linearised plant is singular there (the free hub's rigid rotation) "
                            "and the hub speed enters the beam equations (full model at speed), so the DC limit is "
                            "not available; give a small positive frequency instead");
    const int nt = f->nt, h = f->nb;
    const rb_bordered *M = f->S[2];
    rb_zbordered_combine(Z, 1.0, f->S[0], 0.0, f->S[1], 0.0, M);
    for (int i = 0; i < f->nb; i++) Z->col[i] = M->col[i];
    Z->corner = M->corner;
    if (rb_zbordered_factor(Z) != 0)
        return rb_error_set(err, RB_ERR_LAPACK, "frequency 0: the limit system of the free hub is singular");
    load_rhs(f, X);
    rb_zbordered_solve(Z, X, NU, nt);
    double complex gamma[NU];
    for (int i = 0; i < NU; i++) {
        gamma[i] = X[(size_t)i * nt + h];
        X[(size_t)i * nt + h] = 0.0; /* Q_b only: the rates vanish, gamma enters through C_a */
    }
    outputs(f, X, 0.0, 0.0, Y);
    const int rows_zero = border_row_zero(f->S[0]) && border_row_zero(f->S[1]);
    for (int i = 0; i < NU; i++) {
        const double complex *x = X + (size_t)i * nt;
        /* alpha = -gamma / w^2 + O(1): infinite unless gamma = 0, i.e. the input exerts no net
           torque (E_h = 0) and the hub row has no beam terms in A and B; then the hub row at
           order w^2 gives alpha = -(M_hb Q_b) / M_hh exactly */
        double complex alpha = NAN;
        int known = 0;
        if (f->E[(size_t)i * nt + h] == 0.0 && rows_zero) {
            double complex s = 0.0;
            for (int j = 0; j < f->nb; j++) s += M->row[j] * x[j];
            alpha = -s / M->corner;
            gamma[i] = 0.0;
            known = 1;
        }
        for (int o = 0; o < NY; o++) {
            const double c0 = f->C[0][(size_t)o * nt + h], c1 = f->C[1][(size_t)o * nt + h];
            double complex *y = &Y[o * NU + i];
            *y += f->C[2][(size_t)o * nt + h] * gamma[i];
            if (c0 == 0.0 && c1 == 0.0) continue;
            if (known) {
                *y += c0 * alpha;
            } else if (c1 == 0.0 && gamma[i] != 0.0) {
                *y = creal(-c0 * gamma[i]) < 0 ? -INFINITY : INFINITY; /* a double integrator */
            } else {
                *y = NAN;
                if (undetermined) (*undetermined)++;
            }
        }
    }
    return RB_OK;
}

/* magnitude and phase (-180, 180] of y; an infinite real y: phase 0 or -180 */
static void polar(double complex y, double *mag, double *ph)
{
    if (isinf(creal(y)) && cimag(y) == 0.0) {
        *mag = INFINITY;
        *ph = creal(y) > 0 ? 0.0 : -180.0;
        return;
    }
    *mag = cabs(y);
    *ph = carg(y) * (180.0 / M_PI);
    if (*ph >= 180.0) *ph -= 360.0; /* a negative real number: -180 */
}

static rb_status check_frequencies(const rb_freqresp *f, int n, const double *omega, rb_error *err)
{
    for (int k = 0; k < n; k++) {
        if (!isfinite(omega[k]) || omega[k] < 0)
            return rb_error_set(err, RB_ERR_RANGE, "frequency %d is %g rad/s: accepted finite values >= 0", k + 1,
                                omega[k]);
        if (k > 0 && !(omega[k] > omega[k - 1]))
            return rb_error_set(err, RB_ERR_RANGE,
                                "frequency %d (%g rad/s) is not above the one before (%g rad/s): the list must "
                                "increase strictly",
                                k + 1, omega[k], omega[k - 1]);
        if (f->sfr && omega[k] > rb_sampled_fr_nyquist(f->sfr))
            return rb_error_set(err, RB_ERR_RANGE,
                                "frequency %d is %g rad/s, above the Nyquist frequency pi / control.sample_time = "
                                "%g rad/s of the digital loop: its response is only defined up to there",
                                k + 1, omega[k], rb_sampled_fr_nyquist(f->sfr));
    }
    return RB_OK;
}

/* Y at omega; *resonance: exactly on an undamped resonance or a pole on the unit circle */
static rb_status response_at(const rb_freqresp *f, rb_zbordered *Z, double complex *X, rb_sampled_fr_work *sw,
                             double w, double complex *Y, int *resonance, int *undetermined, rb_error *err)
{
    *resonance = 0;
    if (f->sfr) {
        if (rb_sampled_fr_point(f->sfr, sw, w, Y) == 0) return RB_OK;
        if (w == 0.0)
            return rb_error_set(err, RB_ERR_UNSUPPORTED,
                                "frequency 0: the digital loop has a pole at z = 1 (the free hub's rigid rotation, "
                                "which only an MEF with mef.g1 > 0 holds); give a small positive frequency instead");
    } else {
        const double complex s = I * w, s2 = -w * w;
        rb_zbordered_combine(Z, 1.0, f->S[0], s, f->S[1], s2, f->S[2]);
        if (rb_zbordered_factor(Z) == 0) {
            load_rhs(f, X);
            rb_zbordered_solve(Z, X, NU, f->nt);
            outputs(f, X, s, s2, Y);
            return RB_OK;
        }
        if (w == 0.0) return dc_limit(f, Z, X, Y, undetermined, err);
    }
    *resonance = 1; /* infinite, phase undefined */
    for (int j = 0; j < NY * NU; j++) Y[j] = NAN;
    return RB_OK;
}

rb_status rb_freqresp_eval(const rb_freqresp *f, int n, const double *omega, double *re, double *im, double *mag,
                           double *phase_deg, int *undetermined, rb_error *err)
{
    if (undetermined) *undetermined = 0;
    if (!f || !omega || n < 1) return rb_error_set(err, RB_ERR_INVALID, "rb_freqresp_eval: no frequencies");
    rb_status st = check_frequencies(f, n, omega, err);
    if (st != RB_OK) return st;
    rb_zbordered *Z = rb_zbordered_create(f->nb, f->d->kd, f->d->has_hub);
    double complex *X = malloc((size_t)NU * f->nt * sizeof *X);
    rb_sampled_fr_work *sw = f->sfr ? rb_sampled_fr_work_create(f->sfr) : NULL;
    if (!Z || !X || (f->sfr && !sw)) {
        rb_zbordered_destroy(Z);
        free(X);
        rb_sampled_fr_work_destroy(sw);
        return rb_error_set(err, RB_ERR_NOMEM, "out of memory (frequency response)");
    }
    double prev[NY * NU];
    for (int k = 0; k < n && st == RB_OK; k++) {
        double complex Y[NY * NU];
        int resonance = 0;
        st = response_at(f, Z, X, sw, omega[k], Y, &resonance, undetermined, err);
        for (int j = 0; j < NY * NU && st == RB_OK; j++) {
            const size_t at = (size_t)k * NY * NU + j;
            double m, ph;
            polar(Y[j], &m, &ph);
            if (resonance) m = INFINITY;
            if (k > 0 && isfinite(ph) && isfinite(prev[j])) /* unwrap along the path */
                ph -= 360.0 * round((ph - prev[j]) / 360.0);
            if (re) re[at] = creal(Y[j]);
            if (im) im[at] = cimag(Y[j]);
            if (mag) mag[at] = m;
            if (phase_deg) phase_deg[at] = ph;
            if (isfinite(ph)) prev[j] = ph;
            else if (k == 0) prev[j] = NAN;
        }
    }
    rb_zbordered_destroy(Z);
    rb_sampled_fr_work_destroy(sw);
    free(X);
    return st;
}
