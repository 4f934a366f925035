/*
 * Time-domain models against independent references:
 *  - bordered band solver against dense LAPACK; analytic Jacobian against central differences;
 *  - static pluck shape against the cantilever formula v = d x^2 (3L - x) / (2 L^3), root
 *    reactions against S0 = -P, M0 = P L;
 *  - free, unforced hub: the Hamiltonian and the angular momentum stay constant;
 *  - free vibration at constant speed (clamped and free hub, simplified and full) has the
 *    frequency of the modal solver;
 *  - Kane et al. spin-up: the unstiffened linear model diverges, the simplified and full models
 *    stay bounded and agree, results converge under mesh and tolerance refinement;
 *  - rigid limit: a very stiff beam under constant torque follows alpha'' = tau / (I_h + I_b);
 *  - a torque table interpolated (off its midpoints too); the spin-up's hub angle against the
 *    integral of its speed profile;
 *  - a run that cannot go on stops with RB_ERR_SOLVER, the time reached, and its rows;
 *  - a tapered table with rotary inertia and a tip body: energy, angular momentum (and its
 *    value (I_h + I_b) W, I_b in closed form) with the hub free; the pluck frequency of
 *    every model against the modal solver with the same tip body;
 *  - the steady stretch u(L) of the full model with a tip mass against the bar's closed form.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dynamics/dynamics.h"
#include "fe/assembly.h"
#include "linalg/bordered.h"
#include "rotbeam.h"
#include "sim_trace.h"

/* ---- helpers --------------------------------------------------------------------------- */

static rb_params kane_beam(int n)
{
    /* Kane, Ryan & Banerjee: L = 10 m, rho A = 1.2 kg/m, EI = 1.4e4 N m^2, EA = 2.8e7 N, R = 0 */
    rb_params p;
    rb_params_default(&p);
    p.beam.length = 10.0;
    p.beam.density = 3000.0;
    p.beam.area = 4e-4;
    p.beam.youngs_modulus = 7e10;
    p.beam.second_moment = 2e-7;
    p.hub.radius = 0.0;
    p.elements = n;
    return p;
}

/* Hann-windowed periodogram of the tip deflection at frequency w */
static double periodogram(const trace *tr, double w)
{
    const double t0 = tr->s[0].t, T = tr->s[tr->n - 1].t - t0;
    double c = 0, s = 0;
    for (int i = 0; i < tr->n; i++) {
        const double t = tr->s[i].t - t0, h = 0.5 - 0.5 * cos(2 * M_PI * t / T);
        c += h * tr->s[i].tip_deflection * cos(w * t);
        s += h * tr->s[i].tip_deflection * sin(w * t);
    }
    return c * c + s * s;
}

/* Frequency of the dominant oscillation of the tip: a rough value from the zero crossings,
   refined by a golden-section search for the peak of the windowed periodogram. A crossing
   count alone is biased by the higher-mode content of the pluck when a higher frequency is
   close to a multiple of the first. */
static double crossing_frequency(const trace *tr, double t_from)
{
    double first = -1, last = -1;
    int count = 0;
    for (int i = 1; i < tr->n; i++) {
        const double a = tr->s[i - 1].tip_deflection, b = tr->s[i].tip_deflection;
        if (tr->s[i].t < t_from || !(a < 0 && b >= 0)) continue;
        const double tc = tr->s[i - 1].t + (tr->s[i].t - tr->s[i - 1].t) * (-a) / (b - a);
        if (first < 0) first = tc;
        else count++;
        last = tc;
    }
    if (count < 3) fail_msg("only %d periods seen", count);
    const double w0 = 2 * M_PI * count / (last - first), g = 0.5 * (sqrt(5.0) - 1);
    double lo = 0.95 * w0, hi = 1.05 * w0;
    double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo), f1 = periodogram(tr, x1), f2 = periodogram(tr, x2);
    while (hi - lo > 1e-10 * w0) {
        if (f1 > f2) {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - g * (hi - lo);
            f1 = periodogram(tr, x1);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + g * (hi - lo);
            f2 = periodogram(tr, x2);
        }
    }
    return 0.5 * (lo + hi);
}

/* ---- linear algebra and Jacobian --------------------------------------------------------- */

static void test_bordered_solver(void **state)
{
    (void)state;
    for (int border = 0; border < 2; border++) {
        const int nb = 23, kd = 3, N = nb + border;
        rb_bordered *m = rb_bordered_create(nb, kd, border);
        double *A = calloc((size_t)N * N, sizeof *A), x[24], b[24], y[24];
        for (int i = 0; i < nb; i++)
            for (int j = 0; j < nb; j++)
                if (abs(i - j) <= kd) {
                    const double v = (i == j ? 10.0 : 0.0) + sin(1.0 + i + 3.0 * j);
                    rb_bordered_add(m, i, j, v);
                    A[i * N + j] = v;
                }
        if (border) {
            for (int i = 0; i < nb; i++) {
                m->col[i] = A[i * N + nb] = cos(0.3 * i);
                m->row[i] = A[nb * N + i] = sin(0.7 * i + 1);
            }
            m->corner = A[nb * N + nb] = 3.0;
        }
        for (int i = 0; i < N; i++) x[i] = b[i] = 1.0 + 0.1 * i;
        rb_bordered_matvec(m, x, y);
        for (int i = 0; i < N; i++) {
            double s = 0;
            for (int j = 0; j < N; j++) s += A[i * N + j] * x[j];
            assert_true(fabs(s - y[i]) < 1e-12 * (1 + fabs(s)));
        }
        assert_int_equal(rb_bordered_factor(m), 0);
        assert_int_equal(rb_bordered_solve(m, x), 0);
        lapack_int ipiv[24];
        assert_int_equal(LAPACKE_dgesv(LAPACK_ROW_MAJOR, N, 1, A, N, ipiv, b, 1), 0);
        for (int i = 0; i < N; i++) assert_true(fabs(x[i] - b[i]) < 1e-12 * (1 + fabs(b[i])));
        free(A);
        rb_bordered_destroy(m);
    }
}

static void check_partials(const rb_dyn *d, const char *what)
{
    const int N = d->N;
    double q[40], w[40], a[40], r0[40], r1[40], x[40], y[40], xb[40], yb[40];
    assert_true(N <= 40);
    for (int i = 0; i < N; i++) {
        q[i] = 1e-2 * sin(i + 1.0);
        w[i] = 0.3 * cos(2.0 * i + 0.5);
        a[i] = 0.7 * sin(3.0 * i);
    }
    const double t = 1.3;
    rb_bordered *S = rb_bordered_create(d->nb, d->kd, d->has_hub);
    rb_dyn_work *ws = rb_dyn_work_create(d);
    assert_non_null(ws);
    for (int which = 0; which < 3; which++) {
        rb_dyn_partials(d, t, q, w, a, which == 0, which == 1, which == 2, S, ws);
        for (int j = 0; j < N; j++) {
            double *z = which == 0 ? q : which == 1 ? w : a;
            const double h = 1e-6 * fmax(1.0, fabs(z[j])), keep = z[j];
            z[j] = keep + h;
            rb_dyn_residual(d, t, q, w, a, NULL, r1, NULL, ws);
            z[j] = keep - h;
            rb_dyn_residual(d, t, q, w, a, NULL, r0, NULL, ws);
            z[j] = keep;
            for (int i = 0; i < N; i++) x[i] = i == j;
            rb_dyn_to_band(d, x, xb);
            rb_bordered_matvec(S, xb, yb);
            rb_dyn_from_band(d, yb, y);
            for (int i = 0; i < N; i++) {
                const double fd = (r1[i] - r0[i]) / (2 * h);
                if (!(fabs(fd - y[i]) <= 1e-5 * (1e-3 + fabs(fd))))
                    fail_msg("%s, partial %d (%d,%d): difference %g, analytic %g", what, which, i, j, fd, y[i]);
            }
        }
    }
    rb_bordered_destroy(S);
    rb_dyn_work_destroy(ws);
}

/* The beam of test_jacobian_against_differences, uniform or (table != 0) as a property table
   with a rotary inertia column and a tip body: the spin softening K_v1 then differs from M_v,
   which the MEF partials once mixed up (they took element 0's m_v for its k_v1). */
static void jacobian_beam(rb_params *p, int table)
{
    rb_params_default(p);
    p->elements = 4;
    p->beam.youngs_modulus = 2e4; /* comparable magnitudes keep the difference quotients clean */
    p->beam.area = 1e-2;
    p->mesh_node = 0.3 * p->beam.length; /* piezo patch end */
    if (!table) return;
    const double L = p->beam.length, m = p->beam.density * p->beam.area;
    const double EI = p->beam.youngs_modulus * p->beam.second_moment, EA = p->beam.youngs_modulus * p->beam.area;
    p->sections.n = 3;
    for (int i = 0; i < 3; i++) {
        p->sections.station[i] = (i == 1 ? 0.45 : 0.5 * i) * L;
        p->sections.mass[i] = m * (1.0 - 0.3 * i);
        p->sections.ei_inplane[i] = p->sections.ei_flapwise[i] = EI * (1.0 - 0.35 * i);
        p->sections.ea[i] = EA * (1.0 - 0.2 * i);
        p->sections.rotary_inertia[i] = 0.5 * m * L * L * (1.0 - 0.4 * i);
    }
    p->tip.mass = 0.3 * m * L;
    p->tip.inertia = 0.05 * m * L * L * L;
}

static void test_jacobian_against_differences(void **state)
{
    (void)state;
    for (int table = 0; table < 2; table++) {
    rb_params p;
    jacobian_beam(&p, table);
    rb_fe *fe = NULL;
    assert_int_equal(rb_fe_create(&p, &fe, NULL), RB_OK);
    for (int control = 0; control < 2; control++)
        for (int model = 0; model < 3; model++)
            for (int prof = 0; prof < 3; prof++) {
                rb_sim_options o;
                rb_sim_options_default(&o);
                o.model = (rb_dyn_model)model;
                o.profile = (rb_motion_profile)prof;
                o.speed = 2.0;
                o.spinup_time = 3.0;
                o.torque = 1.0;
                if (control) { /* ideal PPF + MEF + Rayleigh damping */
                    if (prof == RB_MOTION_TORQUE) continue;
                    o.control.ppf_enabled = 1;
                    o.control.ppf_patch_length = p.mesh_node;
                    o.control.ppf_gain = 0.7;
                    o.control.mef_enabled = 1;
                    o.control.mef_g1 = 3.0;
                    o.control.mef_g2 = 2.0;
                    o.control.mef_g3 = 1.5;
                    fe->damping_mass = 0.3; /* fe was assembled before the loop */
                    fe->damping_stiffness = 0.01;
                }
                rb_dyn *d = NULL;
                rb_error err;
                if (rb_dyn_create(fe, &o, &d, &err) != RB_OK) fail_msg("%s", err.message);
                char what[96];
                snprintf(what, sizeof what, "model %d profile %d control %d table %d", model, prof, control, table);
                check_partials(d, what);
                rb_dyn_destroy(d);
            }
    rb_fe_destroy(fe);
    }
}

/* R(t, q, w, a; u) is a pure function: the model is not written, the workspace carries nothing
   from one call to the next (one filled with NaN gives the same bits), and the held inputs of a
   digital controller enter only as -tau in the hub row and -M_a in the row of theta(l_p) */
static void test_residual_is_pure(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    p.elements = 5;
    p.mesh_node = 0.4 * p.beam.length;
    rb_fe *fe = NULL;
    assert_int_equal(rb_fe_create(&p, &fe, NULL), RB_OK);
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.profile = RB_MOTION_SPINUP;
    o.control.ppf_enabled = o.control.mef_enabled = 1;
    o.control.ppf_patch_length = p.mesh_node;
    o.control.mef_g1 = o.control.mef_g2 = o.control.mef_g3 = 1.0;
    o.control.sample_time = 1e-3;
    rb_dyn *d = NULL;
    assert_int_equal(rb_dyn_create(fe, &o, &d, NULL), RB_OK);
    assert_true(d->sampled && d->has_hub && d->N <= 40);
    const int N = d->N;
    double q[40], w[40], a[40], r0[40], r1[40], r2[40], e0 = 0, e1 = 0, h0 = 0, h1 = 0;
    for (int i = 0; i < N; i++) {
        q[i] = 1e-2 * sin(i + 0.3);
        w[i] = 0.2 * cos(1.5 * i);
        a[i] = 0.4 * sin(2.0 * i + 1.0);
    }
    rb_dyn copy;
    memcpy(&copy, d, sizeof copy);
    const size_t nab = (size_t)d->D->n * (size_t)(d->D->kd + 1);
    double *Dab = malloc(nab * sizeof *Dab);
    assert_non_null(Dab);
    memcpy(Dab, d->D->ab, nab * sizeof *Dab);
    rb_dyn_work *w1 = rb_dyn_work_create(d), *w2 = rb_dyn_work_create(d);
    assert_non_null(w1);
    assert_non_null(w2);
    const int nw = (fe->nv > fe->nu ? fe->nv : fe->nu) + 1;
    for (int i = 0; i < nw; i++) w2->t1[i] = w2->t2[i] = w2->t3[i] = w2->t4[i] = NAN;
    rb_bordered *S1 = rb_bordered_create(d->nb, d->kd, d->has_hub), *S2 = rb_bordered_create(d->nb, d->kd, d->has_hub);
    const double t = 0.7;
    rb_dyn_residual(d, t, q, w, a, NULL, r0, NULL, w1);
    rb_dyn_residual(d, t, q, w, a, NULL, r1, NULL, w2);
    rb_dyn_partials(d, t, q, w, a, 1.0, 0.5, 0.25, S1, w1);
    for (int i = 0; i < nw; i++) w2->t1[i] = w2->t2[i] = w2->t3[i] = w2->t4[i] = NAN;
    rb_dyn_partials(d, t, q, w, a, 1.0, 0.5, 0.25, S2, w2);
    rb_dyn_energy(d, t, q, w, &e0, &h0, w1);
    for (int i = 0; i < nw; i++) w2->t1[i] = w2->t2[i] = w2->t3[i] = w2->t4[i] = NAN;
    rb_dyn_energy(d, t, q, w, &e1, &h1, w2);
    assert_memory_equal(r0, r1, (size_t)N * sizeof *r0);
    assert_memory_equal(S1->ab, S2->ab, (size_t)S1->nb * (size_t)S1->ldab * sizeof *S1->ab);
    assert_memory_equal(S1->row, S2->row, (size_t)S1->nb * sizeof *S1->row);
    assert_memory_equal(S1->col, S2->col, (size_t)S1->nb * sizeof *S1->col);
    assert_true(S1->corner == S2->corner && e0 == e1 && h0 == h1);
    assert_memory_equal(&copy, d, sizeof copy);
    assert_memory_equal(Dab, d->D->ab, nab * sizeof *Dab);
    const rb_dyn_held u = {2.5, -0.75};
    rb_dyn_residual(d, t, q, w, a, &u, r2, NULL, w1);
    for (int i = 0; i < N; i++) {
        const double want = i == d->oa ? -u.tau : i == d->itp ? -u.moment : 0.0;
        if (!(fabs(r2[i] - r0[i] - want) <= 1e-13 * (1.0 + fabs(r0[i]))))
            fail_msg("row %d: R(u) - R(0) = %.17g, expected %g", i, r2[i] - r0[i], want);
    }
    rb_bordered_destroy(S1);
    rb_bordered_destroy(S2);
    rb_dyn_work_destroy(w1);
    rb_dyn_work_destroy(w2);
    rb_dyn_work_destroy(NULL);
    free(Dab);
    rb_dyn_destroy(d);
    rb_fe_destroy(fe);
}

/* ---- statics and reactions --------------------------------------------------------------- */

static void test_static_pluck_shape(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    p.elements = 7;
    rb_fe *fe = NULL;
    assert_int_equal(rb_fe_create(&p, &fe, NULL), RB_OK);
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = RB_MODEL_FULL;
    o.speed = 0.0;
    o.tip_deflection = 0.02;
    rb_dyn *d = NULL;
    assert_int_equal(rb_dyn_create(fe, &o, &d, NULL), RB_OK);
    double q[64], w[64], a[64];
    assert_int_equal(rb_dyn_initial_state(d, q, w, a, NULL), RB_OK);
    const double L = fe->L, dtip = o.tip_deflection;
    for (int k = 1; k <= fe->n; k++) {
        const double x = fe->x[k];
        const double v = dtip * x * x * (3 * L - x) / (2 * L * L * L);
        const double th = dtip * (6 * L * x - 3 * x * x) / (2 * L * L * L);
        assert_true(fabs(q[d->ov + 2 * (k - 1)] - v) < 1e-13);
        assert_true(fabs(q[d->ov + 2 * (k - 1) + 1] - th) < 1e-12);
    }
    /* released from rest: reactions of the static tip force P = 3 EI d / L^3 */
    for (int i = 0; i < d->N; i++) a[i] = 0.0;
    double S0, M0;
    rb_dyn_root_forces(d, 0.0, q, w, a, NULL, &S0, &M0);
    const double P = 3 * fe->EI * dtip / (L * L * L);
    assert_true(fabs(S0 + P) < 1e-12 * P);
    assert_true(fabs(M0 - P * L) < 1e-12 * P * L);
    rb_dyn_destroy(d);
    rb_fe_destroy(fe);
}

/* ---- conservation laws -------------------------------------------------------------------- */

static void test_free_hub_conservation(void **state)
{
    (void)state;
    for (int model = 0; model < 2; model++) {
        rb_params p;
        rb_params_default(&p);
        p.elements = 8;
        rb_sim_options o;
        rb_sim_options_default(&o);
        o.model = (rb_dyn_model)model;
        o.profile = RB_MOTION_TORQUE;
        o.torque = 0.0;
        o.speed = 3.0;
        o.tip_deflection = 0.01;
        o.duration = 2.0;
        o.step = 0.01;
        o.rtol = 1e-7;
        o.atol = 1e-9;
        trace tr = {0};
        run_ok(&p, &o, &tr);
        /* scale of the vibration energy: (1/2) P d with P the static tip force */
        const double EI = p.beam.youngs_modulus * p.beam.second_moment, L = p.beam.length;
        const double evib = 0.5 * 3 * EI * o.tip_deflection * o.tip_deflection / (L * L * L);
        double dE = 0, dH = 0, swing = 0;
        for (int i = 0; i < tr.n; i++) {
            dE = fmax(dE, fabs(tr.s[i].energy - tr.s[0].energy));
            dH = fmax(dH, fabs(tr.s[i].angular_momentum - tr.s[0].angular_momentum));
            swing = fmax(swing, fabs(tr.s[i].hub_speed - o.speed));
        }
        if (!(dE < 1e-4 * evib)) fail_msg("model %d: energy drift %g J (vibration energy %g J)", model, dE, evib);
        if (!(dH < 1e-10 * fabs(tr.s[0].angular_momentum))) fail_msg("model %d: momentum drift %g", model, dH);
        assert_true(swing > 1e-4); /* the hub really exchanged momentum with the beam */
        free(tr.s);
    }
}

/* ---- free vibration frequency against the modal solver ---------------------------------- */

static void test_pluck_frequency_matches_modes(void **state)
{
    (void)state;
    const struct {
        rb_dyn_model model;
        rb_motion_profile profile;
        rb_hub_bc hub;
        rb_dyn_model modal;
    } cases[] = {
        {RB_MODEL_SIMPLIFIED, RB_MOTION_CONSTANT, RB_HUB_CLAMPED, RB_MODEL_SIMPLIFIED},
        {RB_MODEL_FULL, RB_MOTION_CONSTANT, RB_HUB_CLAMPED, RB_MODEL_FULL},
        {RB_MODEL_SIMPLIFIED, RB_MOTION_TORQUE, RB_HUB_FREE, RB_MODEL_SIMPLIFIED},
        {RB_MODEL_FULL, RB_MOTION_TORQUE, RB_HUB_FREE, RB_MODEL_FULL},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        rb_params p;
        rb_params_default(&p);
        p.elements = 10;
        const double W = 3.0;
        rb_modal_options mo = {cases[c].hub, RB_PLANE_INPLANE, cases[c].modal, 1};
        rb_modal *m = NULL;
        double w1;
        assert_int_equal(rb_modal_create(&p, &mo, &m, NULL), RB_OK);
        assert_int_equal(rb_modal_solve(m, W, &w1, NULL, NULL, NULL), RB_OK);
        rb_modal_destroy(m);
        rb_sim_options o;
        rb_sim_options_default(&o);
        o.model = cases[c].model;
        o.profile = cases[c].profile;
        o.speed = W;
        o.tip_deflection = 1e-3; /* small: linear regime */
        o.duration = 15 * 2 * M_PI / w1;
        o.step = 2 * M_PI / w1 / 200;
        o.rtol = 1e-7;
        o.atol = 1e-9;
        trace tr = {0};
        run_ok(&p, &o, &tr);
        const double f = crossing_frequency(&tr, 0.0);
        fprintf(stderr, "case %zu: simulated %.8g modal %.8g rel %.2e\n", c, f, w1, (f - w1) / w1);
        /* the issue asks for 1e-3; BDF2 at rtol 1e-7 does better */
        if (!(fabs(f - w1) < 1e-4 * w1)) fail_msg("case %zu: simulated %.8g rad/s, modal %.8g rad/s", c, f, w1);
        free(tr.s);
    }
}

/* ---- Kane et al. spin-up ------------------------------------------------------------------- */

static double max_abs_tip(const trace *tr)
{
    double m = 0;
    for (int i = 0; i < tr->n; i++) m = fmax(m, fabs(tr->s[i].tip_deflection));
    return m;
}

static double max_tip_difference(const trace *a, const trace *b)
{
    assert_int_equal(a->n, b->n);
    double m = 0;
    for (int i = 0; i < a->n; i++) m = fmax(m, fabs(a->s[i].tip_deflection - b->s[i].tip_deflection));
    return m;
}

static void kane_options(rb_sim_options *o, rb_dyn_model model, double rtol)
{
    rb_sim_options_default(o);
    o->model = model;
    o->profile = RB_MOTION_SPINUP;
    o->speed = 6.0;
    o->spinup_time = 15.0;
    o->duration = 20.0;
    o->step = 0.05;
    o->rtol = rtol;
    o->atol = 1e-9;
}

static void test_kane_spinup(void **state)
{
    (void)state;
    rb_params p = kane_beam(12);
    rb_sim_options o;
    trace full = {0}, simp = {0}, lin = {0};
    kane_options(&o, RB_MODEL_FULL, 1e-7);
    run_ok(&p, &o, &full);
    kane_options(&o, RB_MODEL_SIMPLIFIED, 1e-7);
    run_ok(&p, &o, &simp);
    kane_options(&o, RB_MODEL_LINEAR, 1e-7);
    rb_error err;
    rb_status st = run(&p, &o, &lin, &err); /* may stop on overflow: either way it diverges */
    const double lin_max = st == RB_OK ? max_abs_tip(&lin) : INFINITY;
    const double fmax_ = max_abs_tip(&full), smax = max_abs_tip(&simp);
    if (!(lin_max > 100.0)) fail_msg("linear model stayed bounded: %g m", lin_max);
    if (!(fmax_ < 1.0 && smax < 1.0 && fmax_ > 0.1)) fail_msg("stiffened tips: full %g m, simplified %g m", fmax_, smax);
    /* the tip lags during the spin-up */
    assert_true(full.s[(int)(8.0 / 0.05)].tip_deflection < 0);
    const double diff = max_tip_difference(&full, &simp);
    if (!(diff < 0.01 * fmax_)) fail_msg("full and simplified differ by %g m (peak %g m)", diff, fmax_);
    free(full.s);
    free(simp.s);
    free(lin.s);
}

static void test_kane_convergence(void **state)
{
    (void)state;
    rb_sim_options o;
    /* mesh: n = 3, 6, 12 against n = 24 (simplified model) */
    const int ns[3] = {3, 6, 12};
    trace ref = {0};
    rb_params p = kane_beam(24);
    kane_options(&o, RB_MODEL_SIMPLIFIED, 1e-8);
    run_ok(&p, &o, &ref);
    double e[3];
    for (int i = 0; i < 3; i++) {
        trace tr = {0};
        p = kane_beam(ns[i]);
        run_ok(&p, &o, &tr);
        e[i] = max_tip_difference(&tr, &ref);
        free(tr.s);
    }
    if (!(e[1] < 0.5 * e[0] && e[2] < 0.5 * e[1])) fail_msg("mesh errors %g %g %g", e[0], e[1], e[2]);
    /* tolerance: rtol = 1e-4, 1e-5, 1e-6 against 1e-9 (n = 8, full model) */
    p = kane_beam(8);
    trace tref = {0};
    kane_options(&o, RB_MODEL_FULL, 1e-9);
    run_ok(&p, &o, &tref);
    const double tols[3] = {1e-4, 1e-5, 1e-6};
    double et[3];
    for (int i = 0; i < 3; i++) {
        trace tr = {0};
        kane_options(&o, RB_MODEL_FULL, tols[i]);
        run_ok(&p, &o, &tr);
        et[i] = max_tip_difference(&tr, &tref);
        free(tr.s);
    }
    if (!(et[1] < et[0] && et[2] < et[1] && et[2] < 1e-3)) fail_msg("tolerance errors %g %g %g", et[0], et[1], et[2]);
    free(ref.s);
    free(tref.s);
}

/* ---- rigid limit and failures --------------------------------------------------------------- */

static void test_rigid_limit(void **state)
{
    (void)state;
    for (int model = 0; model < 2; model++) {
        rb_params p;
        rb_params_default(&p);
        p.beam.youngs_modulus *= 1e6;
        p.elements = 6;
        rb_sim_options o;
        rb_sim_options_default(&o);
        o.model = (rb_dyn_model)model;
        o.profile = RB_MOTION_TORQUE;
        o.speed = 0.0;
        o.torque = 2.5;
        o.duration = 2.0;
        o.step = 0.1;
        o.rtol = 1e-9;
        o.atol = 1e-12;
        trace tr = {0};
        run_ok(&p, &o, &tr);
        const double rhoA = p.beam.density * p.beam.area, R = p.hub.radius, L = p.beam.length;
        const double J = p.hub.inertia + rhoA * (pow(R + L, 3) - pow(R, 3)) / 3;
        const rb_sample *end = &tr.s[tr.n - 1];
        const double want = 0.5 * o.torque / J * end->t * end->t;
        if (!(fabs(end->hub_angle - want) < 1e-5 * want)) fail_msg("rigid limit: %.10g rad, want %.10g", end->hub_angle, want);
        assert_true(fabs(end->hub_speed - o.torque / J * end->t) < 1e-5 * o.torque / J * end->t);
        free(tr.s);
    }
}

static void test_torque_table_and_failure(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    p.elements = 4;
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.profile = RB_MOTION_TORQUE;
    o.model = RB_MODEL_SIMPLIFIED;
    o.speed = 0.0;
    o.duration = 3.0;
    o.step = 0.25;
    const double tt[3] = {0.0, 1.0, 2.0}, tv[3] = {0.0, 4.0, 4.0};
    o.torque_t = tt;
    o.torque_v = tv;
    o.torque_n = 3;
    trace tr = {0};
    run_ok(&p, &o, &tr);
    assert_int_equal(tr.n, 13);
    assert_true(fabs(tr.s[2].hub_torque - 2.0) < 1e-14); /* interpolated at t = 0.5 */
    /* off the midpoint too (an interpolation from the wrong end agrees at t = 0.5 only) */
    assert_true(fabs(tr.s[1].hub_torque - 1.0) < 1e-14);
    assert_true(fabs(tr.s[3].hub_torque - 3.0) < 1e-14);
    assert_true(fabs(tr.s[12].hub_torque - 4.0) < 1e-14); /* held after the table */
    free(tr.s);
    /* a decreasing time is rejected */
    const double bad[3] = {0.0, 2.0, 1.0};
    o.torque_t = bad;
    rb_sim *s = NULL;
    rb_error err;
    assert_int_equal(rb_sim_create(&p, &o, &s, &err), RB_ERR_INVALID);
    assert_non_null(strstr(err.message, "increasing"));
    /* too few steps allowed: stops with the time reached and keeps its rows */
    o.torque_t = NULL;
    o.torque = 1.0;
    o.max_steps = 5;
    o.tip_deflection = 0.01;
    memset(&tr, 0, sizeof tr);
    assert_int_equal(run(&p, &o, &tr, &err), RB_ERR_SOLVER);
    assert_non_null(strstr(err.message, "t = "));
    assert_true(tr.n >= 1);
    free(tr.s);
}

/* The prescribed spin-up's hub angle against the integral of its speed profile (Kane et al.:
   alpha' = (W/T) [t - (T/2 pi) sin(2 pi t/T)], W after T), by Simpson's rule on 2000 intervals
   (error < 1e-12 rad) before T and alpha = W (t - T/2) after (the sine integrates to 0). */
static double spinup_angle(double W, double T, double t)
{
    if (t >= T) return W * (t - 0.5 * T);
    const int n = 2000;
    const double h = t / n;
    double sum = 0.0;
    for (int i = 0; i <= n; i++) {
        const double s = i * h, f = W / T * (s - T / (2 * M_PI) * sin(2 * M_PI * s / T));
        sum += (i == 0 || i == n ? 1.0 : i % 2 ? 4.0 : 2.0) * f;
    }
    return sum * h / 3.0;
}

static void test_spinup_hub_angle(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    p.elements = 4;
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = RB_MODEL_SIMPLIFIED;
    o.profile = RB_MOTION_SPINUP;
    o.speed = 2.0;
    o.spinup_time = 1.0;
    o.duration = 2.0;
    o.step = 0.125;
    trace tr = {0};
    run_ok(&p, &o, &tr);
    assert_int_equal(tr.n, 17);
    for (int i = 0; i < tr.n; i++) {
        const double ref = spinup_angle(o.speed, o.spinup_time, tr.s[i].t);
        if (!(fabs(tr.s[i].hub_angle - ref) < 1e-11))
            fail_msg("t = %g s: hub angle %.15g rad, the integral of the speed %.15g rad", tr.s[i].t,
                     tr.s[i].hub_angle, ref);
    }
    free(tr.s);
}

/* ---- a tapered blade with rotary inertia and a tip body (issue 11) ------------------------- */

/* The Table 1 beam made tapered by a table (mass, EI, EA falling to the tip, rotary inertia)
   and loaded by a tip body of about a fifth of the beam's mass. */
static rb_params tip_body_beam(int n)
{
    rb_params p;
    rb_params_default(&p);
    p.elements = n;
    const double L = p.beam.length, st[4] = {0.0, 0.3, 0.75, L};
    rb_section_table *t = &p.sections;
    t->n = 4;
    for (int i = 0; i < 4; i++) {
        const double s = st[i] / L;
        t->station[i] = st[i];
        t->mass[i] = 0.3 - 0.12 * s;
        t->ei_inplane[i] = 0.65 - 0.3 * s;
        t->ei_flapwise[i] = 50.0 * t->ei_inplane[i];
        t->ea[i] = 7e6 - 2e6 * s;
        t->rotary_inertia[i] = 2e-5 * (1.0 - 0.5 * s);
    }
    p.tip.mass = 0.06;
    p.tip.inertia = 1.5e-4;
    return p;
}

static void test_tip_body_conservation(void **state)
{
    (void)state;
    for (int model = 0; model < 2; model++) {
        rb_params p = tip_body_beam(8);
        rb_sim_options o;
        rb_sim_options_default(&o);
        o.model = (rb_dyn_model)model;
        o.profile = RB_MOTION_TORQUE;
        o.torque = 0.0;
        o.speed = 3.0;
        o.tip_deflection = 0.01;
        o.duration = 2.0;
        o.step = 0.01;
        o.rtol = 1e-7;
        o.atol = 1e-9;
        trace tr = {0};
        run_ok(&p, &o, &tr);
        /* at rest relative to the hub, H = (I_h + m_a) W with m_a = I_b + O(pluck^2): the tip
           body's m (R+L)^2 + J and the rotary inertia are in I_b (closed form here) */
        const double R = p.hub.radius, L = p.beam.length;
        double ib = 0.0;
        for (int i = 0; i + 1 < p.sections.n; i++) { /* m linear: Simpson is exact for m (R+x)^2 */
            const rb_section_table *t = &p.sections;
            const double a = t->station[i], b = t->station[i + 1], c = 0.5 * (a + b);
            const double mc = 0.5 * (t->mass[i] + t->mass[i + 1]);
            ib += (b - a) / 6.0 *
                  (t->mass[i] * (R + a) * (R + a) + 4 * mc * (R + c) * (R + c) + t->mass[i + 1] * (R + b) * (R + b));
            ib += (b - a) * 0.5 * (t->rotary_inertia[i] + t->rotary_inertia[i + 1]);
        }
        ib += p.tip.mass * (R + L) * (R + L) + p.tip.inertia;
        const double H0 = (p.hub.inertia + ib) * o.speed;
        if (!(fabs(tr.s[0].angular_momentum - H0) < 1e-4 * H0))
            fail_msg("model %d: H(0) = %.10g, (I_h + I_b) W = %.10g", model, tr.s[0].angular_momentum, H0);
        const double L3 = L * L * L, evib = 0.5 * 3 * 0.5 * o.tip_deflection * o.tip_deflection / L3;
        double dE = 0, dH = 0, swing = 0;
        for (int i = 0; i < tr.n; i++) {
            dE = fmax(dE, fabs(tr.s[i].energy - tr.s[0].energy));
            dH = fmax(dH, fabs(tr.s[i].angular_momentum - tr.s[0].angular_momentum));
            swing = fmax(swing, fabs(tr.s[i].hub_speed - o.speed));
        }
        if (!(dE < 1e-4 * evib)) fail_msg("model %d: energy drift %g J (vibration energy %g J)", model, dE, evib);
        if (!(dH < 1e-10 * fabs(tr.s[0].angular_momentum))) fail_msg("model %d: momentum drift %g", model, dH);
        assert_true(swing > 1e-4);
        free(tr.s);
    }
}

static void test_tip_body_pluck_frequency(void **state)
{
    (void)state;
    const struct {
        rb_dyn_model model;
        rb_motion_profile profile;
        rb_hub_bc hub;
        rb_dyn_model modal;
    } cases[] = {
        {RB_MODEL_SIMPLIFIED, RB_MOTION_CONSTANT, RB_HUB_CLAMPED, RB_MODEL_SIMPLIFIED},
        {RB_MODEL_FULL, RB_MOTION_CONSTANT, RB_HUB_CLAMPED, RB_MODEL_FULL},
        {RB_MODEL_SIMPLIFIED, RB_MOTION_TORQUE, RB_HUB_FREE, RB_MODEL_SIMPLIFIED},
        {RB_MODEL_FULL, RB_MOTION_TORQUE, RB_HUB_FREE, RB_MODEL_FULL},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        rb_params p = tip_body_beam(10);
        const double W = 3.0;
        rb_modal_options mo = {cases[c].hub, RB_PLANE_INPLANE, cases[c].modal, 1};
        rb_modal *m = NULL;
        double w1, w1_bare;
        assert_int_equal(rb_modal_create(&p, &mo, &m, NULL), RB_OK);
        assert_int_equal(rb_modal_solve(m, W, &w1, NULL, NULL, NULL), RB_OK);
        rb_modal_destroy(m);
        rb_params bare = p;
        bare.tip.mass = bare.tip.inertia = 0.0;
        assert_int_equal(rb_modal_create(&bare, &mo, &m, NULL), RB_OK);
        assert_int_equal(rb_modal_solve(m, W, &w1_bare, NULL, NULL, NULL), RB_OK);
        rb_modal_destroy(m);
        assert_true(w1 < 0.9 * w1_bare); /* the tip body matters */
        rb_sim_options o;
        rb_sim_options_default(&o);
        o.model = cases[c].model;
        o.profile = cases[c].profile;
        o.speed = W;
        o.tip_deflection = 1e-3;
        o.duration = 15 * 2 * M_PI / w1;
        o.step = 2 * M_PI / w1 / 200;
        o.rtol = 1e-7;
        o.atol = 1e-9;
        trace tr = {0};
        run_ok(&p, &o, &tr);
        const double f = crossing_frequency(&tr, 0.0);
        fprintf(stderr, "tip body case %zu: simulated %.8g modal %.8g (bare beam %.6g) rel %.2e\n", c, f, w1,
                w1_bare, (f - w1) / w1);
        if (!(fabs(f - w1) < 1e-4 * w1)) fail_msg("case %zu: simulated %.8g rad/s, modal %.8g rad/s", c, f, w1);
        free(tr.s);
    }
}

/* The steady stretch of the full model at a constant speed W with a tip mass m on a hub of
   radius R, against the bar's closed form: EA u'' + rho A W^2 (R + x + u) = 0, u(0) = 0,
   EA u'(L) = m W^2 (R + L + u(L)); with k^2 = rho A W^2 / EA, u = A sin kx + R cos kx - (R + x).
   Linear elements are nodally exact for the load; the FE error of the small k^2 u term is
   2.6e-8 (measured), the bound 1e-7. The tip mass's load m W^2 (R + L) makes 72% of the
   stretch: a load m W^2 L (the hub radius left out) gives 23% less. */
static void test_steady_stretch_with_tip_mass(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    p.elements = 10;
    p.hub.radius = 0.5;
    p.tip.mass = 0.3;
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = RB_MODEL_FULL;
    o.profile = RB_MOTION_CONSTANT;
    o.speed = 50.0;
    o.duration = 0.02;
    o.step = 0.01;
    trace tr = {0};
    run_ok(&p, &o, &tr);
    const double R = p.hub.radius, L = p.beam.length, W = o.speed, m = p.tip.mass;
    const double EA = p.beam.youngs_modulus * p.beam.area, rhoA = p.beam.density * p.beam.area;
    const double k = W * sqrt(rhoA / EA), s = sin(k * L), c = cos(k * L);
    const double A = (EA * (1.0 + R * k * s) + m * W * W * R * c) / (EA * k * c - m * W * W * s);
    const double utip = A * s + R * c - (R + L);
    assert_true(tr.n == 3 && utip > 0.0);
    for (int i = 0; i < tr.n; i++)
        if (!(fabs(tr.s[i].tip_axial - utip) < 1e-7 * utip))
            fail_msg("t = %g s: u(L) = %.12g m, closed form %.12g m", tr.s[i].t, tr.s[i].tip_axial, utip);
    free(tr.s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bordered_solver),
        cmocka_unit_test(test_jacobian_against_differences),
        cmocka_unit_test(test_residual_is_pure),
        cmocka_unit_test(test_static_pluck_shape),
        cmocka_unit_test(test_free_hub_conservation),
        cmocka_unit_test(test_pluck_frequency_matches_modes),
        cmocka_unit_test(test_kane_spinup),
        cmocka_unit_test(test_kane_convergence),
        cmocka_unit_test(test_rigid_limit),
        cmocka_unit_test(test_torque_table_and_failure),
        cmocka_unit_test(test_spinup_hub_angle),
        cmocka_unit_test(test_tip_body_conservation),
        cmocka_unit_test(test_tip_body_pluck_frequency),
        cmocka_unit_test(test_steady_stretch_with_tip_mass),
    };
    return cmocka_run_group_tests_name("dynamics", tests, NULL, NULL);
}
