/*
 * The root reactions of the time-domain models (#13.9) against balance laws, not against the
 * code's own formulas:
 *  - torque: the torque of the hub on the beam (rb_sample.root_torque) equals the time rate of
 *    the beam's angular momentum about the hub axis, H_b = angular_momentum - I_h hub_speed,
 *    differentiated numerically (4th-order central differences of a dense, tightly converged
 *    output) along nonlinear runs: large pluck at rest and at speed, full, simplified and linear
 *    models, a spin-up, a free hub under a torque and under PPF + MEF; with a free hub also
 *    I_h alpha'' = tau_motor - root_torque. The linear identity root_shear R - root_moment,
 *    which the column held before, is shown to miss the same reference by far more;
 *  - shear: root_shear equals the linear momentum balance of the beam in the rotating frame,
 *    S = dP_y/dt + alpha' P_x with P the beam's momentum, from integrals of the Hermite and
 *    linear shape functions written here, at the consistent initial states of several runs.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "dynamics/dynamics.h"
#include "fe/assembly.h"
#include "rotbeam.h"
#include "sim_trace.h"

typedef struct torque_case {
    const char *name;
    rb_dyn_model model;
    rb_motion_profile profile;
    double speed, pluck, torque, spinup_time;
    int ppf, mef;
} torque_case;

typedef struct torque_errors {
    double exact, linear, scale; /* max |error| of root_torque and of S0 R - M0; max |dH_b/dt| */
    double hub;                  /* free hub: max |I_h alpha'' - (tau - root_torque)| */
    double at_002;               /* relative error of S0 R - M0 at t = 0.02 s */
    double t_worst;              /* where root_torque is farthest from the reference */
} torque_errors;

/* Runs the case with dense output (step h) and compares both torques with dH_b/dt. */
static torque_errors torque_balance(const torque_case *c, double h, double duration)
{
    rb_params p;
    rb_params_default(&p);
    p.elements = 3; /* the balance is exact on any mesh; few elements keep the highest mode
                       (~650 rad/s transverse) resolved by the differences */
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = c->model;
    o.profile = c->profile;
    o.speed = c->speed;
    o.tip_deflection = c->pluck;
    o.torque = c->torque;
    o.spinup_time = c->spinup_time > 0 ? c->spinup_time : o.spinup_time;
    o.control.ppf_enabled = c->ppf;
    o.control.mef_enabled = c->mef;
    if (c->mef) o.control.mef_g1 = o.control.mef_g2 = 15.0, o.control.mef_g3 = 10.0;
    o.duration = duration;
    o.step = h;
    o.rtol = 1e-12;
    o.atol = 1e-14;
    trace tr = {0};
    run_ok(&p, &o, &tr);
    const double Ih = p.hub.inertia, R = p.hub.radius;
    torque_errors e = {0};
    for (int i = 2; i + 2 < tr.n; i++) {
        double Hb[5];
        for (int k = 0; k < 5; k++)
            Hb[k] = tr.s[i - 2 + k].angular_momentum - Ih * tr.s[i - 2 + k].hub_speed;
        const double rate = (Hb[0] - 8 * Hb[1] + 8 * Hb[3] - Hb[4]) / (12 * h);
        const rb_sample *s = &tr.s[i];
        const double lin = s->root_shear * R - s->root_moment;
        if (fabs(s->root_torque - rate) > e.exact) e.t_worst = s->t;
        e.exact = fmax(e.exact, fabs(s->root_torque - rate));
        e.linear = fmax(e.linear, fabs(lin - rate));
        e.scale = fmax(e.scale, fabs(rate));
        if (fabs(s->t - 0.02) < 0.5 * h) e.at_002 = fabs(lin - rate) / fabs(rate);
        if (c->profile == RB_MOTION_TORQUE || c->mef)
            e.hub = fmax(e.hub, fabs(Ih * s->hub_acceleration - (s->hub_torque - s->root_torque)));
    }
    free(tr.s);
    return e;
}

static void test_root_torque_is_the_momentum_rate(void **state)
{
    (void)state;
    const torque_case cases[] = {
        {"simplified, at rest, 5 cm pluck", RB_MODEL_SIMPLIFIED, RB_MOTION_CONSTANT, 0.0, 0.05, 0, 0, 0, 0},
        {"simplified, 3 rad/s, 5 cm pluck", RB_MODEL_SIMPLIFIED, RB_MOTION_CONSTANT, 3.0, 0.05, 0, 0, 0, 0},
        {"full, 3 rad/s, 5 cm pluck", RB_MODEL_FULL, RB_MOTION_CONSTANT, 3.0, 0.05, 0, 0, 0, 0},
        {"linear, 3 rad/s, 5 cm pluck", RB_MODEL_LINEAR, RB_MOTION_CONSTANT, 3.0, 0.05, 0, 0, 0, 0},
        {"simplified, spin-up to 4 rad/s in 0.3 s, 3 cm pluck", RB_MODEL_SIMPLIFIED, RB_MOTION_SPINUP, 4.0, 0.03, 0,
         0.3, 0, 0},
        {"full, free hub, 2 N m, 5 cm pluck", RB_MODEL_FULL, RB_MOTION_TORQUE, 1.0, 0.05, 2.0, 0, 0, 0},
        {"simplified, free hub, PPF + MEF, 5 cm pluck", RB_MODEL_SIMPLIFIED, RB_MOTION_CONSTANT, 1.0, 0.05, 0, 0, 1,
         1},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        const torque_errors e = torque_balance(&cases[k], 1e-5, 0.06);
        print_message("%-52s root_torque %.2e, S0 R - M0 %.2e (of %.3g N m; at 0.02 s %.2e); hub eq. %.1e; worst at %.5f s\n",
                      cases[k].name, e.exact / e.scale, e.linear / e.scale, e.scale, e.at_002, e.hub / e.scale, e.t_worst);
        /* The reference is limited by the integration (rtol 1e-12): measured 3e-7 .. 2e-5 of the
           largest torque (the free hub's axial modes are the least resolved; the free hub's
           equation holds at interpolated output times to ~2e-5). At a prescribed speed 0 the
           two torques coincide in theory (alpha' = alpha'' = 0); elsewhere the linear identity
           misses the reference by 2e-3 .. 0.9 of the largest torque. */
        if (!(e.exact < 1e-4 * e.scale)) fail_msg("%s: root_torque off by %g of %g", cases[k].name, e.exact, e.scale);
        if (cases[k].speed == 0.0 && cases[k].profile == RB_MOTION_CONSTANT) {
            if (!(e.linear < 1e-4 * e.scale))
                fail_msg("%s: S0 R - M0 should be exact at rest (%g)", cases[k].name, e.linear);
        } else if (!(e.linear > 20 * e.exact && e.linear > 1e-3 * e.scale)) {
            fail_msg("%s: the linear identity is not distinguished (%g vs %g)", cases[k].name, e.linear, e.exact);
        }
        if (!(e.hub < 1e-4 * e.scale)) fail_msg("%s: I_h alpha'' != tau - root_torque (%g)", cases[k].name, e.hub);
    }
}

/* ---- root shear: linear momentum balance ------------------------------------------------- */

/* int rho A N_v over an element of length l: Hermite [v1, t1, v2, t2] -> l/2, l^2/12, l/2, -l^2/12 */
static double integral_v(const double *v, int n, double l)
{
    double s = 0.0, prev_v = 0.0, prev_t = 0.0; /* the clamped root node */
    for (int e = 0; e < n; e++) {
        const double v2 = v[2 * e], t2 = v[2 * e + 1];
        s += 0.5 * l * (prev_v + v2) + l * l / 12.0 * (prev_t - t2);
        prev_v = v2, prev_t = t2;
    }
    return s;
}

/* int N_u u over the elements (linear, u(0) = 0) */
static double integral_u(const double *u, int n, double l)
{
    double s = 0.0, prev = 0.0;
    for (int e = 0; e < n; e++) s += 0.5 * l * (prev + u[e]), prev = u[e];
    return s;
}

static void test_root_shear_is_the_momentum_rate(void **state)
{
    (void)state;
    const struct {
        rb_dyn_model model;
        rb_motion_profile profile;
        double speed, torque;
    } cases[] = {{RB_MODEL_SIMPLIFIED, RB_MOTION_CONSTANT, 0.0, 0},
                 {RB_MODEL_SIMPLIFIED, RB_MOTION_CONSTANT, 4.0, 0},
                 {RB_MODEL_LINEAR, RB_MOTION_CONSTANT, 4.0, 0},
                 {RB_MODEL_FULL, RB_MOTION_CONSTANT, 4.0, 0},
                 {RB_MODEL_FULL, RB_MOTION_TORQUE, 3.0, 5.0},
                 {RB_MODEL_SIMPLIFIED, RB_MOTION_TORQUE, 0.0, 5.0}};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        rb_params p;
        rb_params_default(&p);
        p.elements = 9;
        rb_fe *fe = NULL;
        assert_int_equal(rb_fe_create(&p, &fe, NULL), RB_OK);
        rb_sim_options o;
        rb_sim_options_default(&o);
        o.model = cases[k].model;
        o.profile = cases[k].profile;
        o.speed = cases[k].speed;
        o.torque = cases[k].torque;
        o.tip_deflection = 0.05;
        rb_dyn *d = NULL;
        assert_int_equal(rb_dyn_create(fe, &o, &d, NULL), RB_OK);
        double q[64], w[64], a[64];
        assert_int_equal(rb_dyn_initial_state(d, q, w, a, NULL), RB_OK);
        rb_hub_state h;
        rb_dyn_hub(d, 0.0, q, w, a, &h);
        const int n = fe->n;
        const double rhoA = p.beam.density * p.beam.area, l = p.beam.length / n, L = p.beam.length,
                     R = p.hub.radius;
        /* at rest relative to the hub (w = 0): dP_y/dt + alpha' P_x
           = rho A int [(R + x + u) alpha'' + v''] - alpha'^2 rho A int v */
        double ref = rhoA * ((R * L + 0.5 * L * L) * h.accel + integral_v(a + d->ov, n, l) -
                             h.speed * h.speed * integral_v(q + d->ov, n, l));
        if (d->has_u) ref += rhoA * h.accel * integral_u(q + d->ou, n, l);
        double S0, M0;
        rb_dyn_root_forces(d, 0.0, q, w, a, NULL, &S0, &M0);
        print_message("case %zu: root_shear %.12g N, momentum balance %.12g N\n", k, S0, ref);
        if (!(fabs(S0 - ref) < 1e-10 * fmax(fabs(ref), 1e-3)))
            fail_msg("case %zu: root_shear %.15g, dP/dt %.15g", k, S0, ref);
        rb_dyn_destroy(d);
        rb_fe_destroy(fe);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_root_torque_is_the_momentum_rate),
        cmocka_unit_test(test_root_shear_is_the_momentum_rate),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
