/*
 * rb_dyn_output_quantities (src/dynamics/output_quantities.c), the hub load, energy and angular
 * momentum of an output row computed with shared products, against the two functions it stands
 * for: the hub load of rb_dyn_residual and rb_dyn_energy. They must agree to round-off (within
 * 1e-13 relative: the forms are summed in another order), for every model, motion profile, with and
 * without the controllers and Rayleigh damping, with a tapered blade with a tip body, at random
 * states. rb_dyn_residual and rb_dyn_energy are checked against physics in test_dynamics
 * (conservation, reactions, frequencies); this test fails as soon as one of the formulas changes
 * without the other.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dynamics/dynamics.h"
#include "fe/assembly.h"
#include "rotbeam.h"

/* deterministic pseudo-random numbers in [-1, 1) */
static double uniform(uint64_t *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) / 4503599627370496.0 - 1.0;
}

static void same_value(double got, double want, const char *what, const char *quantity)
{
    if (!(fabs(got - want) <= 1e-13 * fabs(want)))
        fail_msg("%s: %s %.17g, expected %.17g (relative difference %.2g)", what, quantity, got, want,
                 fabs(got - want) / fabs(want));
}

static void check_states(const rb_dyn *d, const char *what)
{
    const int N = d->N;
    double *q = malloc((size_t)N * sizeof *q), *w = malloc((size_t)N * sizeof *w);
    double *a = malloc((size_t)N * sizeof *a), *r = malloc((size_t)N * sizeof *r);
    assert_non_null(q);
    assert_non_null(w);
    assert_non_null(a);
    assert_non_null(r);
    rb_dyn_work *ws = rb_dyn_work_create(d);
    assert_non_null(ws);
    uint64_t seed = 12345;
    for (int trial = 0; trial < 20; trial++) {
        const double t = 5.0 * (uniform(&seed) + 1.0), scale = trial % 2 ? 1e-3 : 0.3;
        for (int i = 0; i < N; i++) {
            q[i] = scale * uniform(&seed);
            w[i] = scale * 10 * uniform(&seed);
            a[i] = scale * 100 * uniform(&seed);
        }
        double load = NAN, energy = NAN, momentum = NAN, load2 = NAN, energy2 = NAN, momentum2 = NAN;
        const rb_dyn_held held = {0.3 * uniform(&seed), 0.2 * uniform(&seed)}; /* they do not enter the load */
        rb_dyn_residual(d, t, q, w, a, trial % 3 ? &held : NULL, r, &load, ws);
        rb_dyn_energy(d, t, q, w, &energy, &momentum, ws);
        rb_hub_state h;
        rb_dyn_hub(d, t, q, w, a, &h);
        rb_dyn_output_quantities(d, &h, q, w, a, &load2, &energy2, &momentum2, ws);
        same_value(load2, load, what, "hub load");
        same_value(energy2, energy, what, "energy");
        same_value(momentum2, momentum, what, "angular momentum");
        assert_true(load != 0.0 && energy != 0.0); /* the states exercise every term */
        double e3 = NAN;
        rb_dyn_output_quantities(d, &h, q, w, a, NULL, &e3, NULL, ws); /* outputs may be NULL */
        same_value(e3, energy, what, "energy alone");
    }
    rb_dyn_work_destroy(ws);
    free(q);
    free(w);
    free(a);
    free(r);
}

static void check_beam(rb_params *p)
{
    rb_fe *fe = NULL;
    rb_error err;
    if (rb_fe_create(p, &fe, &err) != RB_OK) fail_msg("%s", err.message);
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
                fe->damping_mass = fe->damping_stiffness = 0.0;
                if (control) { /* ideal PPF + MEF + Rayleigh damping */
                    o.control.ppf_enabled = 1;
                    o.control.ppf_patch_length = p->mesh_node;
                    o.control.ppf_gain = 0.7;
                    o.control.mef_enabled = prof != RB_MOTION_TORQUE; /* MEF drives the hub itself */
                    o.control.mef_g1 = 3.0;
                    o.control.mef_g2 = 2.0;
                    o.control.mef_g3 = 1.5;
                    fe->damping_mass = 0.3;
                    fe->damping_stiffness = 0.01;
                }
                rb_dyn *d = NULL;
                if (rb_dyn_create(fe, &o, &d, &err) != RB_OK) fail_msg("%s", err.message);
                char what[96];
                snprintf(what, sizeof what, "model %d profile %d control %d", model, prof, control);
                check_states(d, what);
                rb_dyn_destroy(d);
            }
    rb_fe_destroy(fe);
}

static void test_uniform_beam(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    p.elements = 6;
    p.mesh_node = 0.3 * p.beam.length; /* piezo patch end */
    check_beam(&p);
}

static void test_tapered_blade_with_tip_body(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    p.elements = 5;
    p.mesh_node = 0.4 * p.beam.length;
    p.hub.radius = 0.2;
    p.tip.mass = 0.3;
    p.tip.inertia = 0.01;
    const double L = p.beam.length, m = p.beam.density * p.beam.area;
    const double ei = p.beam.youngs_modulus * p.beam.second_moment, ea = p.beam.youngs_modulus * p.beam.area;
    p.sections.n = 3; /* tapered: mass and stiffness falling to half at the tip */
    for (int k = 0; k < 3; k++) {
        const double f = 1.0 - 0.25 * k;
        p.sections.station[k] = 0.5 * k * L;
        p.sections.mass[k] = f * m;
        p.sections.ei_inplane[k] = p.sections.ei_flapwise[k] = f * ei;
        p.sections.ea[k] = f * ea;
        p.sections.rotary_inertia[k] = 1e-3 * f * m;
    }
    check_beam(&p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_uniform_beam),
        cmocka_unit_test(test_tapered_blade_with_tip_body),
    };
    return cmocka_run_group_tests_name("output_quantities", tests, NULL, NULL);
}
