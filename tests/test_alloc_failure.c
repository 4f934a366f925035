/*
 * Allocation-failure injection (in the style of SQLite's malloc tests).
 *
 * This program is linked with -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free
 * against the static librotbeam.a (see tests/CMakeLists.txt and alloc_inject.h), so every
 * allocation made by the library's own code goes through alloc_inject.c; allocations inside
 * the shared libraries (libc's getline, LAPACKE/OpenBLAS, SUNDIALS — N_Vector, IDA memory —
 * and inih) are not injected.
 *
 * For each operation (a call chain from create to destroy): one unarmed run counts its
 * allocation calls N and records a digest of its results; then for every k = 1..N the run is
 * repeated with the k-th allocation failing. Each run must not crash; it either fails (a
 * non-OK status, a non-empty one-line message, err->status equal to the status returned) or,
 * when the failed allocation had a fallback, succeeds with exactly the unarmed results; and
 * after it the number of live blocks is what it was before (no leak).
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

#include "alloc_inject.h"
#include "rotbeam.h"
#include "analysis_of.h"

#define DATA(name) ROTBEAM_TEST_DATA "/" name
#define EXAMPLE(name) ROTBEAM_TEST_DATA "/../../examples/" name

/* ---- digests of results (FNV-1a over the bits; no allocation) ------------------------------ */

typedef struct digest {
    uint64_t h;
    long n; /* values hashed */
} digest;

static void dg_init(digest *d)
{
    d->h = 1469598103934665603ull;
    d->n = 0;
}

static void dg_bytes(digest *d, const void *p, size_t n)
{
    const unsigned char *c = p;
    for (size_t i = 0; i < n; i++) {
        d->h ^= c[i];
        d->h *= 1099511628211ull;
    }
    d->n++;
}

static void dg_double(digest *d, double x) { dg_bytes(d, &x, sizeof x); }
static void dg_int(digest *d, long x) { dg_bytes(d, &x, sizeof x); }
static void dg_str(digest *d, const char *s) { dg_bytes(d, s ? s : "(null)", strlen(s ? s : "(null)")); }

static void dg_params(digest *d, const rb_params *p)
{
    dg_double(d, p->beam.density);
    dg_double(d, p->beam.youngs_modulus);
    dg_double(d, p->beam.area);
    dg_double(d, p->beam.second_moment);
    dg_double(d, p->beam.length);
    dg_double(d, p->hub.inertia);
    dg_double(d, p->hub.radius);
    dg_int(d, p->elements);
    dg_double(d, p->mesh_node);
    dg_double(d, p->damping_mass);
    dg_double(d, p->damping_stiffness);
}

static void dg_sim_options(digest *d, const rb_sim_options *o)
{
    dg_int(d, o->model);
    dg_int(d, o->profile);
    dg_double(d, o->speed);
    dg_double(d, o->spinup_time);
    dg_double(d, o->torque);
    dg_int(d, o->torque_n);
    for (int i = 0; i < o->torque_n; i++) {
        dg_double(d, o->torque_t[i]);
        dg_double(d, o->torque_v[i]);
    }
    dg_double(d, o->tip_deflection);
    dg_double(d, o->rtol);
    dg_double(d, o->atol);
    dg_double(d, o->duration);
    dg_double(d, o->step);
    dg_int(d, o->max_steps);
    const rb_control_options *c = &o->control;
    dg_int(d, c->ppf_enabled);
    dg_double(d, c->ppf_gain);
    dg_double(d, c->ppf_damping);
    dg_double(d, c->ppf_frequency);
    dg_double(d, c->ppf_patch_length);
    dg_int(d, c->mef_enabled);
    dg_double(d, c->mef_g1);
    dg_double(d, c->mef_g2);
    dg_double(d, c->mef_g3);
    dg_double(d, c->sample_time);
    dg_double(d, c->delay);
}

/* ---- the operations ------------------------------------------------------------------------ */

typedef rb_status (*op_fn)(digest *d, rb_error *err);

/* Small problems: every run is repeated once per allocation call. */
static void small_params(rb_params *p, int elements)
{
    rb_params_default(p);
    p->elements = elements;
}

/* (a) model files and overrides */
static rb_status model_chain(digest *d, rb_error *err, const char *const *files, int nfiles,
                             const char *const *sets, int nsets)
{
    rb_model *m = NULL;
    rb_status s = rb_model_create(&m, err);
    for (int i = 0; s == RB_OK && i < nfiles; i++)
        s = rb_model_read_ini(m, files[i], err);
    for (int i = 0; s == RB_OK && i < nsets; i++)
        s = rb_model_set(m, sets[i], err);
    rb_params p;
    rb_sim_options o;
    if (s == RB_OK)
        s = rb_model_params(m, &p, err);
    if (s == RB_OK)
        s = rb_model_sim_options(m, &o, err);
    if (s == RB_OK) {
        dg_params(d, &p);
        dg_sim_options(d, &o); /* reads the torque table held by m */
    }
    rb_model_destroy(m);
    return s;
}

static rb_status op_model(digest *d, rb_error *err)
{
    static const char *const files[] = {DATA("table1.ini"), EXAMPLE("paper_case2_4.5.ini")};
    static const char *const sets[] = {"mesh.elements=6", "ppf.gain = 0.8", "beam.width=0.002",
                                       "beam.height=0.1"};
    return model_chain(d, err, files, 2, sets, 4);
}

/* (a') a model file naming a torque table (torque_table.c), then replacing it with --set */
static rb_status op_model_torque(digest *d, rb_error *err)
{
    static const char *const files[] = {DATA("torque_ramp.ini")};
    static const char *const sets[] = {"motion.torque_file=" DATA("torque_ramp.csv"),
                                       "output.duration=2"};
    return model_chain(d, err, files, 1, sets, 2);
}

/* (b) Campbell diagrams */
static rb_status campbell_chain(digest *d, rb_error *err, rb_hub_bc hub, rb_dyn_model model,
                                int elements, int count)
{
    rb_params p;
    small_params(&p, elements);
    rb_modal_options mo;
    rb_modal_options_default(&mo);
    mo.hub = hub;
    mo.model = model;
    mo.count = count;
    static const double speeds[] = {0.0, 1.0, 4.5};
    rb_campbell *c = NULL;
    rb_status s = rb_campbell_create(&p, &mo, speeds, 3, NULL, NULL, &c, err);
    if (s == RB_OK) {
        int ns = rb_campbell_speed_count(c), nm = rb_campbell_mode_count(c);
        dg_int(d, ns);
        dg_int(d, nm);
        for (int i = 0; s == RB_OK && i < ns; i++) {
            for (int j = 0; s == RB_OK && j < nm; j++) {
                rb_mode_point pt;
                s = rb_campbell_get(c, i, j, &pt);
                if (s != RB_OK) {
                    snprintf(err->message, sizeof err->message, "rb_campbell_get(%d, %d) failed", i, j);
                    err->status = s;
                    break;
                }
                dg_double(d, pt.speed);
                dg_int(d, pt.mode);
                dg_double(d, pt.omega);
                dg_int(d, pt.branch);
                dg_double(d, pt.mac);
                dg_int(d, pt.ambiguous);
                dg_int(d, pt.field);
                dg_double(d, pt.axial_fraction);
            }
        }
    }
    rb_campbell_destroy(c);
    return s;
}

static rb_status op_campbell_clamped(digest *d, rb_error *err)
{
    return campbell_chain(d, err, RB_HUB_CLAMPED, RB_MODEL_SIMPLIFIED, 6, 3);
}

static rb_status op_campbell_free(digest *d, rb_error *err)
{
    return campbell_chain(d, err, RB_HUB_FREE, RB_MODEL_SIMPLIFIED, 6, 3);
}

static rb_status op_campbell_full(digest *d, rb_error *err)
{
    return campbell_chain(d, err, RB_HUB_CLAMPED, RB_MODEL_FULL, 4, 4);
}

/* (b') one modal plan solved with shapes and axial fractions (free hub, full model) */
static rb_status op_modal_solve(digest *d, rb_error *err)
{
    rb_params p;
    small_params(&p, 4);
    rb_modal_options mo;
    rb_modal_options_default(&mo);
    mo.hub = RB_HUB_FREE;
    mo.model = RB_MODEL_FULL;
    mo.count = 3;
    rb_modal *m = NULL;
    rb_status s = rb_modal_create(&p, &mo, &m, err);
    if (s == RB_OK) {
        enum { MAXSIZE = 64 };
        double omega[3], axial[3], shapes[3 * MAXSIZE];
        int size = rb_modal_shape_size(m);
        assert_true(size > 0 && size <= MAXSIZE);
        for (int k = 0; s == RB_OK && k < 2; k++) {
            s = rb_modal_solve(m, k * 2.0, omega, axial, shapes, err);
            if (s == RB_OK) {
                for (int i = 0; i < 3; i++) {
                    dg_double(d, omega[i]);
                    dg_double(d, axial[i]);
                }
                for (int i = 0; i < 3 * size; i++)
                    dg_double(d, fabs(shapes[i])); /* the sign of a shape is arbitrary */
            }
        }
    }
    rb_modal_destroy(m);
    return s;
}

/* (c) simulations */
static int on_sample(void *user, const rb_sample *r)
{
    digest *d = user;
    dg_double(d, r->t);
    dg_double(d, r->tip_deflection);
    dg_double(d, r->tip_axial);
    dg_double(d, r->hub_angle);
    dg_double(d, r->hub_speed);
    dg_double(d, r->hub_acceleration);
    dg_double(d, r->hub_torque);
    dg_double(d, r->root_shear);
    dg_double(d, r->root_moment);
    dg_double(d, r->energy);
    dg_double(d, r->angular_momentum);
    dg_double(d, r->ppf_moment);
    dg_double(d, r->filter_state);
    dg_double(d, r->mef_torque);
    return 0;
}

static rb_status sim_chain(digest *d, rb_error *err, const rb_sim_options *o)
{
    rb_params p;
    small_params(&p, 4);
    rb_sim *sim = NULL;
    rb_status s = rb_sim_create(&p, o, &sim, err);
    if (s == RB_OK)
        s = rb_sim_run(sim, on_sample, d, NULL, NULL, err);
    if (s == RB_OK) {
        rb_sim_stats st;
        rb_sim_get_stats(sim, &st);
        dg_int(d, st.steps);
        dg_int(d, st.residual_evals);
        dg_int(d, st.jacobian_evals);
        dg_double(d, st.t_reached);
    }
    rb_sim_destroy(sim);
    return s;
}

static void short_run(rb_sim_options *o, rb_dyn_model model)
{
    rb_sim_options_default(o);
    o->model = model;
    o->duration = 0.2;
    o->step = 0.05;
}

static void ppf_mef(rb_sim_options *o)
{
    o->speed = 4.5;
    o->control.ppf_enabled = 1;
    o->control.mef_enabled = 1;
    o->control.mef_g1 = 15;
    o->control.mef_g2 = 15;
    o->control.mef_g3 = 1;
}

static rb_status op_sim_full(digest *d, rb_error *err)
{
    rb_sim_options o;
    short_run(&o, RB_MODEL_FULL);
    o.tip_deflection = 0.01;
    return sim_chain(d, err, &o);
}

static rb_status op_sim_ppf_mef(digest *d, rb_error *err)
{
    rb_sim_options o;
    short_run(&o, RB_MODEL_SIMPLIFIED);
    o.tip_deflection = 0.01;
    ppf_mef(&o);
    return sim_chain(d, err, &o);
}

static rb_status op_sim_digital(digest *d, rb_error *err)
{
    rb_sim_options o;
    short_run(&o, RB_MODEL_SIMPLIFIED);
    o.tip_deflection = 0.01;
    ppf_mef(&o);
    o.control.sample_time = 0.01;
    o.control.delay = 0.015; /* a queue of pending actuations */
    return sim_chain(d, err, &o);
}

static rb_status op_sim_torque_table(digest *d, rb_error *err)
{
    static const double tt[] = {0.0, 0.1, 0.3}, tv[] = {0.0, 0.5, 0.2};
    rb_sim_options o;
    short_run(&o, RB_MODEL_SIMPLIFIED);
    o.profile = RB_MOTION_TORQUE;
    o.torque_t = tt;
    o.torque_v = tv;
    o.torque_n = 3;
    return sim_chain(d, err, &o);
}

/* (d) stability and linearisation */
static rb_status stability_digest(digest *d, rb_error *err, double sample_time, double delay)
{
    rb_params p;
    small_params(&p, 4);
    rb_sim_options o;
    short_run(&o, RB_MODEL_SIMPLIFIED);
    ppf_mef(&o);
    o.control.sample_time = sample_time;
    o.control.delay = delay;
    rb_stability *st = NULL;
    rb_status s = rb_stability_create(&p, ANALYSIS(&o), &st, err);
    if (s == RB_OK) {
        int n = rb_stability_count(st);
        dg_int(d, n);
        for (int i = 0; s == RB_OK && i < n; i++) {
            rb_eigenvalue ev;
            s = rb_stability_get(st, i, &ev);
            assert_int_equal(s, RB_OK);
            dg_double(d, ev.re);
            dg_double(d, ev.im);
            dg_double(d, ev.damping_ratio);
            dg_int(d, ev.rigid);
        }
        dg_int(d, rb_stability_verdict(st));
        dg_int(d, rb_stability_least_damped(st));
        dg_double(d, rb_stability_effective_inertia(st));
    }
    rb_stability_destroy(st);
    return s;
}

static rb_status op_stability(digest *d, rb_error *err) { return stability_digest(d, err, 0.0, 0.0); }

/* the sampled-data analysis of a digital loop, with a fractional delay */
static rb_status op_stability_sampled(digest *d, rb_error *err) { return stability_digest(d, err, 0.01, 0.013); }

static rb_status op_largest_g3(digest *d, rb_error *err)
{
    rb_params p;
    small_params(&p, 3);
    rb_sim_options o;
    short_run(&o, RB_MODEL_SIMPLIFIED);
    ppf_mef(&o);
    double g3 = NAN;
    rb_status s = rb_stability_largest_g3(&p, ANALYSIS(&o), 1000.0, &g3, err);
    if (s == RB_OK) {
        assert_true(g3 > 0.0 && g3 < 1000.0); /* found by bisection: many stability analyses */
        dg_double(d, g3);
    }
    return s;
}

static rb_status op_plant(digest *d, rb_error *err)
{
    rb_params p;
    small_params(&p, 4);
    rb_sim_options o;
    short_run(&o, RB_MODEL_SIMPLIFIED);
    o.speed = 3.0;
    o.control.ppf_patch_length = 0.11;
    rb_plant *pl = NULL;
    rb_status s = rb_plant_create(&p, ANALYSIS(&o), &pl, err);
    if (s == RB_OK) {
        int nx, nu, ny;
        rb_plant_size(pl, &nx, &nu, &ny);
        dg_int(d, nx);
        dg_int(d, nu);
        dg_int(d, ny);
        const int rows[4] = {nx, nx, ny, ny}, cols[4] = {nx, nu, nx, nu};
        const char which[4] = {'A', 'B', 'C', 'D'};
        for (int k = 0; k < 4; k++) {
            const double *M = rb_plant_matrix(pl, which[k]);
            assert_non_null(M);
            for (int i = 0; i < rows[k] * cols[k]; i++)
                dg_double(d, M[i]);
        }
        for (int i = 0; i < nx; i++)
            dg_str(d, rb_plant_state_name(pl, i));
    }
    rb_plant_destroy(pl);
    return s;
}

/* (e) gain tuning: create, gains with default bounds (modal solve, Schur complements), prepare,
   two short starts (stability analyses inside NLopt's callbacks), pick, evaluate */
static rb_status op_tune(digest *d, rb_error *err)
{
    rb_params p;
    small_params(&p, 3);
    rb_sim_options o;
    short_run(&o, RB_MODEL_SIMPLIFIED);
    ppf_mef(&o);
    static const double speeds[] = {0.3, 4.5};
    rb_tune *t = NULL;
    rb_tune_result r;
    rb_status s = rb_tune_create(&p, ANALYSIS(&o), &t, err);
    if (s == RB_OK) s = rb_tune_add_gain(t, RB_TUNE_MEF_G2, err);
    if (s == RB_OK) s = rb_tune_add_gain(t, RB_TUNE_MEF_G3, err);
    if (s == RB_OK) s = rb_tune_set_speeds(t, speeds, 2, err);
    if (s == RB_OK) s = rb_tune_set_starts(t, 2, 5, err);
    if (s == RB_OK) s = rb_tune_set_stopping(t, 1e-3, 6, err);
    if (s == RB_OK) s = rb_tune_run(t, NULL, NULL, &r, err);
    if (s == RB_OK) {
        rb_tune_eval ev;
        rb_tune_speed_eval se[2];
        for (int k = 0; k < 2; k++) dg_double(d, r.gains[k]);
        dg_double(d, r.objective);
        dg_int(d, r.evaluations);
        dg_int(d, r.verdict);
        s = rb_tune_evaluate(t, r.gains, &ev, se, err);
        if (s == RB_OK) {
            dg_double(d, ev.objective);
            dg_double(d, ev.constraint);
            for (int k = 0; k < 2; k++) dg_double(d, se[k].damping);
        }
    }
    rb_tune_destroy(t);
    return s;
}

/* ---- the driver ---------------------------------------------------------------------------- */

static void assert_one_line_message(const char *what, long k, const rb_error *err, rb_status s)
{
    size_t n = strnlen(err->message, sizeof err->message);
    int ok = n > 0 && n < sizeof err->message && err->status == s;
    for (size_t i = 0; ok && i < n; i++)
        ok = (unsigned char)err->message[i] >= 0x20 && err->message[i] != 0x7f;
    if (!ok) {
        print_error("%s, allocation %ld failing: status %s (err->status %s), message \"%.*s\" is empty, "
                    "not one line or disagrees with the status\n",
                    what, k, rb_status_name(s), rb_status_name(err->status), (int)n, err->message);
        fail();
    }
}

static void inject(const char *what, op_fn op)
{
#ifdef ROTBEAM_ALLOC_NOT_WRAPPED
    print_message("%s: skipped: librotbeam is not a static library, its allocations are not wrapped\n", what);
    (void)op;
    skip();
#endif
    rb_error err;
    digest ref, again;

    long live0 = ai_live();
    dg_init(&ref);
    ai_reset();
    rb_status s = op(&ref, &err);
    long n = ai_calls();
    if (s != RB_OK)
        print_error("%s (unarmed): %s: %s\n", what, rb_status_name(s), err.message);
    assert_int_equal(s, RB_OK);
    assert_int_equal(ai_live(), live0);
    if (n == 0) {
        print_message("%s: no allocation seen: is librotbeam static and the test linked with --wrap?\n",
                      what);
        fail();
    }
    dg_init(&again);
    ai_reset();
    assert_int_equal(op(&again, &err), RB_OK);
    assert_int_equal(ai_calls(), n); /* the count is deterministic */
    assert_true(again.h == ref.h && again.n == ref.n);

    long nomem = 0, other = 0, graceful = 0;
    for (long k = 1; k <= n; k++) {
        digest d;
        dg_init(&d);
        memset(&err, 0, sizeof err);
        strcpy(err.message, "(sentinel)\n");
        err.status = RB_OK;
        ai_arm(k);
        s = op(&d, &err);
        int fired = ai_fired();
        if (getenv("AI_STACK") && atol(getenv("AI_STACK")) == k)
            ai_print_fired_stack();
        ai_reset();
        long live = ai_live();
        if (live != live0) {
            print_error("%s, allocation %ld of %ld failing (%s: %s): %ld block(s) leaked\n", what, k, n,
                        rb_status_name(s), s == RB_OK ? "" : err.message, live - live0);
            fail();
        }
        assert_true(fired);
        if (s == RB_OK) {
            if (d.h != ref.h || d.n != ref.n) {
                print_error("%s, allocation %ld of %ld failing: succeeded with results that differ "
                            "from the unarmed run\n",
                            what, k, n);
                fail();
            }
            graceful++;
        } else {
            assert_one_line_message(what, k, &err, s);
            if (s == RB_ERR_NOMEM)
                nomem++;
            else
                other++;
            if (getenv("AI_VERBOSE"))
                print_message("%s k=%ld: %s: %s\n", what, k, rb_status_name(s), err.message);
        }
    }
    print_message("%-22s %4ld injection points: %ld RB_ERR_NOMEM, %ld other errors, %ld recovered\n", what,
                  n, nomem, other, graceful);
}

#define INJECT_TEST(op)                                                                           \
    static void test_##op(void **state)                                                           \
    {                                                                                             \
        (void)state;                                                                              \
        inject(#op, op);                                                                          \
    }

INJECT_TEST(op_model)
INJECT_TEST(op_model_torque)
INJECT_TEST(op_campbell_clamped)
INJECT_TEST(op_campbell_free)
INJECT_TEST(op_campbell_full)
INJECT_TEST(op_modal_solve)
INJECT_TEST(op_sim_full)
INJECT_TEST(op_sim_ppf_mef)
INJECT_TEST(op_sim_digital)
INJECT_TEST(op_sim_torque_table)
INJECT_TEST(op_stability)
INJECT_TEST(op_stability_sampled)
INJECT_TEST(op_largest_g3)
INJECT_TEST(op_plant)
INJECT_TEST(op_tune)

/* The wrappers themselves: counting, one failure, live blocks, untracked frees pass through. */
static void test_wrappers(void **state)
{
    (void)state;
    long live0 = ai_live();
    ai_arm(2);
    void *a = malloc(16), *b = calloc(4, 8), *c = malloc(8);
    assert_non_null(a);
    assert_null(b);
    assert_non_null(c);
    assert_true(ai_fired());
    assert_int_equal(ai_calls(), 3);
    assert_int_equal(ai_live(), live0 + 2);
    /* through a volatile pointer: GCC's -Wuse-after-free does not know that a failed realloc
       leaves the block valid */
    void *(*volatile re)(void *, size_t) = realloc;
    ai_arm(1);
    void *r = re(c, 1024);
    assert_null(r); /* c is still valid */
    r = re(c, 1024);
    assert_non_null(r);
    assert_int_equal(ai_live(), live0 + 2);
    free(a);
    free(r);
    free(NULL);
    assert_int_equal(ai_live(), live0);
    ai_reset();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_wrappers),
        cmocka_unit_test(test_op_model),
        cmocka_unit_test(test_op_model_torque),
        cmocka_unit_test(test_op_campbell_clamped),
        cmocka_unit_test(test_op_campbell_free),
        cmocka_unit_test(test_op_campbell_full),
        cmocka_unit_test(test_op_modal_solve),
        cmocka_unit_test(test_op_sim_full),
        cmocka_unit_test(test_op_sim_ppf_mef),
        cmocka_unit_test(test_op_sim_digital),
        cmocka_unit_test(test_op_sim_torque_table),
        cmocka_unit_test(test_op_stability),
        cmocka_unit_test(test_op_stability_sampled),
        cmocka_unit_test(test_op_largest_g3),
        cmocka_unit_test(test_op_plant),
        cmocka_unit_test(test_op_tune),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
