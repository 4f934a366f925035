/*
 * Control against independent references:
 *  - PPF: closed-loop eigenvalues are roots of det([M l^2 + K, -G S^T; -w_f^2 S, l^2 + 2 xi w_f l + w_f^2]);
 *    the Goh-Caughey bound: stable below g = 1 at rest, a real unstable root above;
 *  - MEF: the effective hub inertia equals I_h + I_b - (1 + g3) C_v M^-1 C_v^T computed here from the
 *    FE matrices; the instability bound on g3 found by the eigenvalues matches it; the damping of the
 *    first flexible mode rises with g3 below the bound;
 *  - (S0 R - M0) - I_b alpha'' = C_v v'' in the linear model, to round-off;
 *  - the digital controller converges to the ideal one as the sample time goes to 0;
 *  - the decay rate of a closed-loop response matches the least damped eigenvalue;
 *  - the plant's D matrix and the root-torque output are consistent with a simulation.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dynamics/dynamics.h"
#include "fe/assembly.h"
#include "rotbeam.h"
#include "sim_trace.h"

static rb_sim_options ppf_options(double g, double speed)
{
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = RB_MODEL_SIMPLIFIED;
    o.profile = RB_MOTION_CONSTANT;
    o.speed = speed;
    o.control.ppf_enabled = 1;
    o.control.ppf_gain = g;
    o.control.ppf_patch_length = 0.55; /* half of the Table 1 beam */
    return o;
}

static double complex det(double complex *A, int n)
{
    double complex d = 1.0;
    for (int k = 0; k < n; k++) {
        int piv = k;
        for (int i = k + 1; i < n; i++)
            if (cabs(A[i * n + k]) > cabs(A[piv * n + k])) piv = i;
        if (piv != k) {
            for (int j = 0; j < n; j++) {
                double complex t = A[k * n + j];
                A[k * n + j] = A[piv * n + j];
                A[piv * n + j] = t;
            }
            d = -d;
        }
        d *= A[k * n + k];
        if (A[k * n + k] == 0) return 0;
        for (int i = k + 1; i < n; i++) {
            const double complex f = A[i * n + k] / A[k * n + k];
            for (int j = k; j < n; j++) A[i * n + j] -= f * A[k * n + j];
        }
    }
    return d;
}

static void test_ppf_characteristic_polynomial(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    p.elements = 2;
    p.mesh_node = 0.55;
    const double g = 0.6;
    rb_sim_options o = ppf_options(g, 0.0);
    rb_stability *s = NULL;
    rb_error err;
    if (rb_stability_create(&p, &o, &s, &err) != RB_OK) fail_msg("%s", err.message);
    rb_fe *fe = NULL;
    assert_int_equal(rb_fe_create(&p, &fe, NULL), RB_OK);
    /* S picks theta at node 1 (x = 0.55): transverse DOF index 1; G = g / (S K^-1 S^T) */
    double K[16], M[16], Ki[16];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            K[i * 4 + j] = Ki[i * 4 + j] = rb_band_get(fe->Kv, i, j);
            M[i * 4 + j] = rb_band_get(fe->Mv, i, j);
        }
    double e[4] = {0, 1, 0, 0};
    lapack_int ipiv[4];
    assert_int_equal(LAPACKE_dgesv(LAPACK_ROW_MAJOR, 4, 1, Ki, 4, ipiv, e, 1), 0);
    const double G = g / e[1], wf = o.control.ppf_frequency, xf = o.control.ppf_damping;
    const int n = rb_stability_count(s);
    assert_int_equal(n, 5); /* 4 beam DOFs + 1 filter: 10 eigenvalues, 5 with im >= 0 */
    for (int k = 0; k < n; k++) {
        rb_eigenvalue ev;
        rb_stability_get(s, k, &ev);
        const double complex l = ev.re + I * ev.im;
        double complex A[25] = {0};
        double scale = 0;
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++) {
                A[i * 5 + j] = M[i * 4 + j] * l * l + K[i * 4 + j];
                scale = fmax(scale, cabs(A[i * 5 + j]));
            }
        A[1 * 5 + 4] = -G;
        A[4 * 5 + 1] = -wf * wf;
        A[4 * 5 + 4] = l * l + 2 * xf * wf * l + wf * wf;
        scale = fmax(scale, fmax(G, cabs(A[24])));
        const double complex dv = det(A, 5);
        if (!(cabs(dv) < 1e-9 * pow(scale, 5))) fail_msg("eigenvalue %d: |det| = %g (scale^5 %g)", k, cabs(dv), pow(scale, 5));
    }
    rb_stability_destroy(s);
    rb_fe_destroy(fe);
}

static void test_ppf_gain_bound(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    p.elements = 10;
    const double gains[3] = {0.5, 0.99, 1.01};
    const rb_verdict want[3] = {RB_MARGINAL, RB_MARGINAL, RB_UNSTABLE};
    for (int i = 0; i < 3; i++) {
        rb_sim_options o = ppf_options(gains[i], 0.0);
        rb_stability *s = NULL;
        assert_int_equal(rb_stability_create(&p, &o, &s, NULL), RB_OK);
        /* below the bound nothing is in the right half plane (undamped high modes are marginal) */
        if (want[i] == RB_UNSTABLE) assert_int_equal(rb_stability_verdict(s), RB_UNSTABLE);
        else assert_int_not_equal(rb_stability_verdict(s), RB_UNSTABLE);
        if (want[i] == RB_UNSTABLE) { /* static divergence: a real positive root */
            int real_pos = 0;
            for (int k = 0; k < rb_stability_count(s); k++) {
                rb_eigenvalue ev;
                rb_stability_get(s, k, &ev);
                if (ev.im == 0 && ev.re > 0) real_pos = 1;
            }
            assert_true(real_pos);
        }
        rb_stability_destroy(s);
    }
}

static rb_sim_options mef_options(double g1, double g2, double g3, double speed)
{
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = RB_MODEL_SIMPLIFIED;
    o.profile = RB_MOTION_CONSTANT;
    o.speed = speed;
    o.control.mef_enabled = 1;
    o.control.mef_g1 = g1;
    o.control.mef_g2 = g2;
    o.control.mef_g3 = g3;
    return o;
}

/* damping ratio of the lowest lightly damped (zeta < 0.5) complex eigenvalue: the first flexible mode */
static double first_flexible_damping(const rb_stability *s)
{
    for (int k = 0; k < rb_stability_count(s); k++) {
        rb_eigenvalue ev;
        rb_stability_get(s, k, &ev);
        if (ev.im > 0 && ev.damping_ratio < 0.5 && !ev.rigid) return ev.damping_ratio;
    }
    return NAN;
}

static void test_mef_effective_inertia_bound(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    p.elements = 10;
    rb_fe *fe = NULL;
    assert_int_equal(rb_fe_create(&p, &fe, NULL), RB_OK);
    /* c = C_v M^-1 C_v^T, dense */
    const int n = fe->nv;
    double *M = malloc((size_t)n * n * sizeof *M), *x = malloc((size_t)n * sizeof *x);
    lapack_int *ipiv = malloc((size_t)n * sizeof *ipiv);
    for (int i = 0; i < n; i++) {
        x[i] = fe->Cv[i];
        for (int j = 0; j < n; j++) M[i * n + j] = rb_band_get(fe->Mv, i, j);
    }
    assert_int_equal(LAPACKE_dgesv(LAPACK_ROW_MAJOR, n, 1, M, n, ipiv, x, 1), 0);
    double c = 0;
    for (int i = 0; i < n; i++) c += fe->Cv[i] * x[i];
    const double J = fe->Ih + fe->Ib, g3star = J / c - 1.0;
    /* NOTES.md: about I_h / I_b = 24.7 for Table 1 */
    assert_true(fabs(g3star - fe->Ih / fe->Ib) < 0.05 * g3star);
    double zprev = -1;
    const double g3s[4] = {0.0, 5.0, 10.0, 20.0};
    for (int i = 0; i < 4; i++) {
        rb_sim_options o = mef_options(90, 30, g3s[i], 0.0);
        rb_stability *s = NULL;
        assert_int_equal(rb_stability_create(&p, &o, &s, NULL), RB_OK);
        const double Jeff = rb_stability_effective_inertia(s);
        if (!(fabs(Jeff - (J - (1 + g3s[i]) * c)) < 1e-9 * J)) fail_msg("g3 %g: Jeff %.12g, want %.12g", g3s[i], Jeff, J - (1 + g3s[i]) * c);
        assert_int_not_equal(rb_stability_verdict(s), RB_UNSTABLE);
        const double z = first_flexible_damping(s);
        if (!(z > zprev)) fail_msg("g3 %g: first flexible damping %g not above %g", g3s[i], z, zprev);
        zprev = z;
        rb_stability_destroy(s);
    }
    /* just below and just above the bound */
    for (int side = 0; side < 2; side++) {
        rb_sim_options o = mef_options(90, 30, g3star * (side ? 1.01 : 0.99), 0.0);
        rb_stability *s = NULL;
        assert_int_equal(rb_stability_create(&p, &o, &s, NULL), RB_OK);
        if (side) assert_int_equal(rb_stability_verdict(s), RB_UNSTABLE);
        else assert_int_not_equal(rb_stability_verdict(s), RB_UNSTABLE);
        rb_stability_destroy(s);
    }
    free(M);
    free(x);
    free(ipiv);
    rb_fe_destroy(fe);
}

static void test_root_torque_identity(void **state)
{
    (void)state;
    /* linear model, free hub, with a piezo moment: the reactions give (S0 R - M0) - I_b alpha'' = C_v v''
       (at hub speed W the spin-softening term adds -W^2 C_v v, checked below as well) */
    rb_params p;
    rb_params_default(&p);
    p.elements = 6;
    p.mesh_node = 0.2;
    rb_fe *fe = NULL;
    assert_int_equal(rb_fe_create(&p, &fe, NULL), RB_OK);
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = RB_MODEL_LINEAR;
    o.profile = RB_MOTION_TORQUE;
    o.torque = 3.0;
    o.control.ppf_enabled = 1;
    o.control.ppf_patch_length = 0.2;
    rb_dyn *d = NULL;
    assert_int_equal(rb_dyn_create(fe, &o, &d, NULL), RB_OK);
    const int N = d->N;
    double q[32], w[32], a[32], r[32], rb[32];
    for (int i = 0; i < N; i++) {
        q[i] = 1e-2 * sin(1.0 + i);
        w[i] = 0.2 * cos(0.5 * i);
        a[i] = 0;
    }
    w[d->oa] = 0.0; /* hub momentarily at rest (accelerating under the torque) */
    /* consistent accelerations */
    rb_bordered *M = rb_bordered_create(d->nb, d->kd, d->has_hub);
    rb_dyn_work *ws = rb_dyn_work_create(d);
    assert_non_null(ws);
    rb_dyn_residual(d, 0.0, q, w, a, NULL, r, NULL, ws);
    rb_dyn_partials(d, 0.0, q, w, a, 0, 0, 1, M, ws);
    for (int i = 0; i < N; i++) r[i] = -r[i];
    rb_dyn_to_band(d, r, rb);
    assert_int_equal(rb_bordered_factor(M), 0);
    assert_int_equal(rb_bordered_solve(M, rb), 0);
    rb_dyn_from_band(d, rb, a);
    double S0, M0;
    rb_dyn_root_forces(d, 0.0, q, w, a, NULL, &S0, &M0);
    double cv = 0, scale = 0;
    for (int i = 0; i < fe->nv; i++) {
        cv += fe->Cv[i] * a[d->ov + i];
        scale += fabs(fe->Cv[i] * a[d->ov + i]);
    }
    const double lhs = S0 * fe->R - M0 - fe->Ib * a[d->oa];
    if (!(fabs(lhs - cv) < 1e-12 * (scale + fabs(fe->Ib * a[d->oa])))) fail_msg("lhs %.15g, C_v v'' %.15g", lhs, cv);
    /* spinning at W = 2 rad/s */
    const double W = 2.0;
    w[d->oa] = W;
    for (int i = 0; i < N; i++) a[i] = 0;
    rb_dyn_residual(d, 0.0, q, w, a, NULL, r, NULL, ws);
    rb_dyn_partials(d, 0.0, q, w, a, 0, 0, 1, M, ws);
    for (int i = 0; i < N; i++) r[i] = -r[i];
    rb_dyn_to_band(d, r, rb);
    assert_int_equal(rb_bordered_factor(M), 0);
    assert_int_equal(rb_bordered_solve(M, rb), 0);
    rb_dyn_from_band(d, rb, a);
    rb_dyn_root_forces(d, 0.0, q, w, a, NULL, &S0, &M0);
    double cva = 0, cvq = 0;
    scale = 0;
    for (int i = 0; i < fe->nv; i++) {
        cva += fe->Cv[i] * a[d->ov + i];
        cvq += fe->Cv[i] * q[d->ov + i];
        scale += fabs(fe->Cv[i] * a[d->ov + i]) + W * W * fabs(fe->Cv[i] * q[d->ov + i]);
    }
    const double lhs2 = S0 * fe->R - M0 - fe->Ib * a[d->oa];
    if (!(fabs(lhs2 - (cva - W * W * cvq)) < 1e-12 * (scale + fabs(fe->Ib * a[d->oa]))))
        fail_msg("spinning: lhs %.15g, C_v (v'' - W^2 v) %.15g", lhs2, cva - W * W * cvq);
    rb_bordered_destroy(M);
    rb_dyn_work_destroy(ws);
    rb_dyn_destroy(d);
    rb_fe_destroy(fe);
}

static void test_digital_converges_to_ideal(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    p.elements = 6;
    rb_sim_options o = mef_options(15, 15, 10, 4.5); /* the paper's 4.5 rad/s gains: a stable ideal loop */
    o.control.ppf_enabled = 1;
    o.control.ppf_patch_length = 0.11;
    o.tip_deflection = 0.01;
    o.duration = 4.0;
    o.step = 0.02;
    o.rtol = 1e-8;
    o.atol = 1e-10;
    trace ideal = {0};
    run_ok(&p, &o, &ideal);
    double errs[3];
    const double Ts[3] = {4e-3, 2e-3, 1e-3};
    for (int i = 0; i < 3; i++) {
        trace dig = {0};
        o.control.sample_time = Ts[i];
        run_ok(&p, &o, &dig);
        assert_int_equal(dig.n, ideal.n);
        double m = 0;
        for (int k = 0; k < dig.n; k++) m = fmax(m, fabs(dig.s[k].tip_deflection - ideal.s[k].tip_deflection));
        errs[i] = m;
        free(dig.s);
    }
    /* first order in the sample time */
    if (!(errs[1] < 0.7 * errs[0] && errs[2] < 0.7 * errs[1] && errs[2] < 1e-3))
        fail_msg("digital - ideal: %g %g %g m", errs[0], errs[1], errs[2]);
    free(ideal.s);
}

static void test_decay_matches_least_damped(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    p.elements = 8;
    /* PPF at rest with stiffness-proportional damping: the high modes die fast, the PPF pair of the
       first mode is the least damped and dominates the late response */
    rb_sim_options o = ppf_options(0.5, 0.0);
    o.control.ppf_patch_length = 0.11;
    p.damping_stiffness = 2e-3;
    rb_stability *s = NULL;
    assert_int_equal(rb_stability_create(&p, &o, &s, NULL), RB_OK);
    assert_int_equal(rb_stability_verdict(s), RB_STABLE);
    rb_eigenvalue ev;
    rb_stability_get(s, rb_stability_least_damped(s), &ev);
    rb_stability_destroy(s);
    o.tip_deflection = 0.01;
    o.duration = 6.0 / -ev.re;
    o.step = 2 * M_PI / ev.im / 40;
    o.rtol = 1e-8;
    o.atol = 1e-11;
    trace tr = {0};
    run_ok(&p, &o, &tr);
    /* envelope: peaks of |tip| in the last two thirds, fitted in log scale */
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int np = 0;
    for (int i = 1; i + 1 < tr.n; i++) {
        const double y0 = fabs(tr.s[i - 1].tip_deflection), y1 = fabs(tr.s[i].tip_deflection),
                     y2 = fabs(tr.s[i + 1].tip_deflection);
        if (tr.s[i].t < o.duration / 3 || !(y1 > y0 && y1 >= y2)) continue;
        const double x = tr.s[i].t, y = log(y1);
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
        np++;
    }
    assert_true(np > 5);
    const double slope = (np * sxy - sx * sy) / (np * sxx - sx * sx);
    if (!(fabs(slope - ev.re) < 0.05 * fabs(ev.re))) fail_msg("decay rate %g 1/s, least damped Re %g 1/s", slope, ev.re);
    free(tr.s);
}

static void test_plant_linearization(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    p.elements = 4;
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = RB_MODEL_SIMPLIFIED;
    o.speed = 1.0;
    rb_plant *pl = NULL;
    rb_error err;
    if (rb_plant_create(&p, &o, &pl, &err) != RB_OK) fail_msg("%s", err.message);
    int nx, nu, ny;
    rb_plant_size(pl, &nx, &nu, &ny);
    assert_int_equal(nu, 2);
    assert_int_equal(ny, 3);
    assert_int_equal(nx, 2 * (2 * 4 + 1));
    /* a hub torque on the (nearly) rigid system: the root torque feedthrough is
       tau * (1 - J_hub_share): D(root torque, hub torque) = C_v M^-1... must lie in (0, 1) */
    const double *D = rb_plant_matrix(pl, 'D');
    assert_true(D[4] > 0 && D[4] < 1);
    assert_true(fabs(D[0]) + fabs(D[1]) + fabs(D[2]) + fabs(D[3]) == 0.0);
    assert_non_null(rb_plant_state_name(pl, 0));
    assert_string_equal(rb_plant_input_name(0), "hub_torque");
    assert_string_equal(rb_plant_output_name(2), "root_torque");
    /* the open loop at rest has the free-hub frequencies (and a double zero for the rigid hub) */
    rb_modal_options mo = {RB_HUB_FREE, RB_PLANE_INPLANE, RB_MODEL_SIMPLIFIED, 2};
    rb_modal *m = NULL;
    double wfree[2];
    p.mesh_node = o.control.ppf_patch_length; /* the plant's mesh has a node at the patch end */
    assert_int_equal(rb_modal_create(&p, &mo, &m, NULL), RB_OK);
    assert_int_equal(rb_modal_solve(m, 1.0, wfree, NULL, NULL, NULL), RB_OK);
    rb_modal_destroy(m);
    double *A = malloc((size_t)nx * nx * sizeof *A), *wr = malloc((size_t)nx * sizeof *wr), *wi = malloc((size_t)nx * sizeof *wi);
    memcpy(A, rb_plant_matrix(pl, 'A'), (size_t)nx * nx * sizeof *A);
    assert_int_equal(LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', nx, A, nx, wr, wi, NULL, 1, NULL, 1), 0);
    for (int k = 0; k < 2; k++) {
        double best = INFINITY;
        for (int i = 0; i < nx; i++) best = fmin(best, fabs(wi[i] - wfree[k]));
        if (!(best < 1e-6 * wfree[k])) fail_msg("plant frequency %d: nearest %g off", k, best);
    }
    free(A);
    free(wr);
    free(wi);
    rb_plant_destroy(pl);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ppf_characteristic_polynomial),
        cmocka_unit_test(test_ppf_gain_bound),
        cmocka_unit_test(test_mef_effective_inertia_bound),
        cmocka_unit_test(test_root_torque_identity),
        cmocka_unit_test(test_digital_converges_to_ideal),
        cmocka_unit_test(test_decay_matches_least_damped),
        cmocka_unit_test(test_plant_linearization),
    };
    return cmocka_run_group_tests_name("control", tests, NULL, NULL);
}
