/*
 * The NULL rule of include/rotbeam.h (issue 13.16), for every public function: each pointer
 * argument a call needs is passed as NULL in turn, with the other arguments valid. A status
 * call answers RB_ERR_INVALID, a void call does nothing, a getter answers 0, NULL or NaN; none
 * may crash. test_header_covered reads include/rotbeam.h and fails when a function declared
 * there has no entry here: adding a function to the header means adding a line to CASES below.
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

#include "rotbeam.h"

#define INV(call) assert_int_equal((call), RB_ERR_INVALID)

typedef struct fixture {
    rb_params p;
    rb_sim_options o;
    rb_analysis_options a;
    rb_modal_options mo;
    rb_model *model;
    rb_modal *modal;
    rb_campbell *camp;
    rb_stability *stab;
    rb_plant *plant;
    rb_tune *tune;
    rb_sim *sim;
    rb_crossings *cross;
} fixture;

static fixture F;

static int setup(void **state)
{
    (void)state;
    rb_params_default(&F.p);
    F.p.elements = 4;
    rb_sim_options_default(&F.o);
    F.o.duration = 0.02;
    F.o.step = 0.01;
    rb_sim_options_analysis(&F.o, &F.a);
    rb_modal_options_default(&F.mo);
    F.mo.count = 2;
    const double speeds[2] = {0.0, 1.0};
    const int h = 1;
    if (rb_model_create(&F.model, NULL) || rb_modal_create(&F.p, &F.mo, &F.modal, NULL) ||
        rb_campbell_create_shapes(&F.p, &F.mo, speeds, 2, NULL, NULL, &F.camp, NULL) ||
        rb_stability_create(&F.p, &F.a, &F.stab, NULL) || rb_plant_create(&F.p, &F.a, &F.plant, NULL) ||
        rb_tune_create(&F.p, &F.a, &F.tune, NULL) || rb_sim_create(&F.p, &F.o, &F.sim, NULL) ||
        rb_campbell_crossings(F.camp, &h, 1, &F.cross, NULL))
        return -1;
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    rb_model_destroy(F.model);
    rb_modal_destroy(F.modal);
    rb_campbell_destroy(F.camp);
    rb_stability_destroy(F.stab);
    rb_plant_destroy(F.plant);
    rb_tune_destroy(F.tune);
    rb_sim_destroy(F.sim);
    rb_crossings_destroy(F.cross);
    return 0;
}

static int progress_ok(void *u, double f) { (void)u; (void)f; return 0; }

static rb_status locus_setup(void *u, double value, rb_params *p, rb_analysis_options *o, rb_error *err)
{
    (void)u; (void)err;
    *p = F.p;
    *o = F.a;
    o->control.mef_enabled = 1;
    o->control.mef_g3 = value;
    return RB_OK;
}

/* One entry per public function: X(name, statements with NULL arguments). */
#define CASES(X)                                                                                     \
    X(rb_version, assert_non_null(rb_version()))                                                     \
    X(rb_status_name, assert_non_null(rb_status_name(RB_OK)))                                        \
    X(rb_status_text, assert_non_null(rb_status_text(RB_OK)))                                        \
    X(rb_params_default, rb_params_default(NULL))                                                    \
    X(rb_params_check, INV(rb_params_check(NULL, NULL)))                                             \
    X(rb_model_create, INV(rb_model_create(NULL, NULL)))                                             \
    X(rb_model_destroy, rb_model_destroy(NULL))                                                      \
    X(rb_model_read_ini, INV(rb_model_read_ini(NULL, "x.ini", NULL));                                \
      INV(rb_model_read_ini(F.model, NULL, NULL)))                                                   \
    X(rb_model_set, INV(rb_model_set(NULL, "beam.length=1", NULL)); INV(rb_model_set(F.model, NULL, NULL))) \
    X(rb_model_set_key, INV(rb_model_set_key(NULL, "beam", "length", "1", "t", 0, NULL));            \
      INV(rb_model_set_key(F.model, NULL, "length", "1", "t", 0, NULL));                             \
      INV(rb_model_set_key(F.model, "beam", NULL, "1", "t", 0, NULL));                               \
      INV(rb_model_set_key(F.model, "beam", "length", NULL, "t", 0, NULL)))                          \
    X(rb_model_params, rb_params pp; INV(rb_model_params(NULL, &pp, NULL)); INV(rb_model_params(F.model, NULL, NULL))) \
    X(rb_model_key_count, assert_true(rb_model_key_count() > 0))                                     \
    X(rb_model_key_info, INV(rb_model_key_info(0, NULL)))                                            \
    X(rb_modal_options_default, rb_modal_options_default(NULL))                                      \
    X(rb_modal_create, rb_modal *m = NULL; INV(rb_modal_create(NULL, &F.mo, &m, NULL));              \
      INV(rb_modal_create(&F.p, NULL, &m, NULL)); INV(rb_modal_create(&F.p, &F.mo, NULL, NULL)); assert_null(m)) \
    X(rb_modal_destroy, rb_modal_destroy(NULL))                                                      \
    X(rb_modal_shape_size, assert_int_equal(rb_modal_shape_size(NULL), 0))                           \
    X(rb_modal_solve, double w[2]; INV(rb_modal_solve(NULL, 0, w, NULL, NULL, NULL));                \
      INV(rb_modal_solve(F.modal, 0, NULL, NULL, NULL, NULL)))                                       \
    X(rb_campbell_create, rb_campbell *c = NULL; const double s[1] = {0};                           \
      INV(rb_campbell_create(NULL, &F.mo, s, 1, NULL, NULL, &c, NULL));                             \
      INV(rb_campbell_create(&F.p, NULL, s, 1, NULL, NULL, &c, NULL));                              \
      INV(rb_campbell_create(&F.p, &F.mo, NULL, 1, progress_ok, NULL, &c, NULL));                   \
      INV(rb_campbell_create(&F.p, &F.mo, s, 1, NULL, NULL, NULL, NULL)); assert_null(c))           \
    X(rb_campbell_create_shapes, rb_campbell *c = NULL; const double s[1] = {0};                    \
      INV(rb_campbell_create_shapes(NULL, &F.mo, s, 1, NULL, NULL, &c, NULL));                      \
      INV(rb_campbell_create_shapes(&F.p, &F.mo, NULL, 1, NULL, NULL, &c, NULL));                   \
      INV(rb_campbell_create_shapes(&F.p, &F.mo, s, 1, NULL, NULL, NULL, NULL)); assert_null(c))    \
    X(rb_campbell_destroy, rb_campbell_destroy(NULL))                                                \
    X(rb_campbell_speed_count, assert_int_equal(rb_campbell_speed_count(NULL), 0))                   \
    X(rb_campbell_mode_count, assert_int_equal(rb_campbell_mode_count(NULL), 0))                     \
    X(rb_campbell_get, rb_mode_point pt; INV(rb_campbell_get(NULL, 0, 0, &pt)); INV(rb_campbell_get(F.camp, 0, 0, NULL))) \
    X(rb_campbell_has_shapes, assert_int_equal(rb_campbell_has_shapes(NULL), 0))                     \
    X(rb_campbell_node_count, assert_int_equal(rb_campbell_node_count(NULL), 0))                     \
    X(rb_campbell_node_position, double x = rb_campbell_node_position(NULL, 0); assert_true(isnan(x) || x == 0)) \
    X(rb_campbell_shape, INV(rb_campbell_shape(NULL, 0, 0, NULL, NULL, NULL, NULL)))                 \
    X(rb_campbell_shape_at, double x[1] = {0.5}, y[1]; INV(rb_campbell_shape_at(NULL, 0, 0, 1, x, y, NULL)); \
      INV(rb_campbell_shape_at(F.camp, 0, 0, 1, NULL, y, NULL)))                                     \
    X(rb_campbell_shape_axial, INV(rb_campbell_shape_axial(NULL, 0, 0, NULL, NULL)))                 \
    X(rb_campbell_crossings, rb_crossings *x = NULL; const int h = 1;                                \
      INV(rb_campbell_crossings(NULL, &h, 1, &x, NULL)); INV(rb_campbell_crossings(F.camp, NULL, 1, &x, NULL)); \
      INV(rb_campbell_crossings(F.camp, &h, 1, NULL, NULL)); assert_null(x))                         \
    X(rb_crossings_destroy, rb_crossings_destroy(NULL))                                              \
    X(rb_crossings_count, assert_int_equal(rb_crossings_count(NULL), 0))                             \
    X(rb_crossings_get, rb_crossing cr; INV(rb_crossings_get(NULL, 0, &cr)); INV(rb_crossings_get(F.cross, 0, NULL))) \
    X(rb_polyfit_shape, double x[6] = {0, .2, .4, .6, .8, 1}, c[RB_POLY_TERMS];                      \
      INV(rb_polyfit_shape(6, NULL, x, NULL, c, NULL, NULL)); INV(rb_polyfit_shape(6, x, NULL, NULL, c, NULL, NULL)); \
      INV(rb_polyfit_shape(6, x, x, NULL, NULL, NULL, NULL)))                                        \
    X(rb_elastodyn_fit, rb_elastodyn_shapes e; INV(rb_elastodyn_fit(NULL, 0, &e, NULL)); INV(rb_elastodyn_fit(&F.p, 0, NULL, NULL))) \
    X(rb_params_time_scale, assert_true(isnan(rb_params_time_scale(NULL))))                          \
    X(rb_control_options_default, rb_control_options_default(NULL, 1.0))                             \
    X(rb_sim_options_default, rb_sim_options_default(NULL))                                          \
    X(rb_sim_options_check, INV(rb_sim_options_check(NULL, NULL)))                                   \
    X(rb_sim_create, rb_sim *s = NULL; INV(rb_sim_create(NULL, &F.o, &s, NULL)); INV(rb_sim_create(&F.p, NULL, &s, NULL)); \
      INV(rb_sim_create(&F.p, &F.o, NULL, NULL)); assert_null(s))                                    \
    X(rb_sim_destroy, rb_sim_destroy(NULL))                                                          \
    X(rb_sim_run, INV(rb_sim_run(NULL, NULL, NULL, NULL, NULL, NULL)))                               \
    X(rb_sim_get_stats, rb_sim_stats st; rb_sim_get_stats(NULL, &st); rb_sim_get_stats(F.sim, NULL)) \
    X(rb_sim_output_time, (void)rb_sim_output_time(0.0, 0.01))                                       \
    X(rb_model_sim_options, rb_sim_options so; INV(rb_model_sim_options(NULL, &so, NULL)); INV(rb_model_sim_options(F.model, NULL, NULL))) \
    X(rb_analysis_options_default, rb_analysis_options_default(NULL))                                \
    X(rb_analysis_options_check, INV(rb_analysis_options_check(NULL, NULL)))                         \
    X(rb_sim_options_analysis, rb_analysis_options an; rb_sim_options_analysis(NULL, &an);           \
      rb_sim_options_analysis(&F.o, NULL))                                                           \
    X(rb_model_analysis_options, rb_analysis_options an; INV(rb_model_analysis_options(NULL, &an, NULL)); \
      INV(rb_model_analysis_options(F.model, NULL, NULL)))                                           \
    X(rb_verdict_name, assert_non_null(rb_verdict_name(RB_STABLE)))                                  \
    X(rb_stability_create, rb_stability *s = NULL; INV(rb_stability_create(NULL, &F.a, &s, NULL)); \
      INV(rb_stability_create(&F.p, NULL, &s, NULL)); INV(rb_stability_create(&F.p, &F.a, NULL, NULL)); assert_null(s)) \
    X(rb_stability_destroy, rb_stability_destroy(NULL))                                              \
    X(rb_stability_count, assert_int_equal(rb_stability_count(NULL), 0))                             \
    X(rb_stability_get, rb_eigenvalue e; INV(rb_stability_get(NULL, 0, &e)); INV(rb_stability_get(F.stab, 0, NULL))) \
    X(rb_stability_verdict, (void)rb_stability_verdict(NULL))                                        \
    X(rb_stability_least_damped, assert_int_equal(rb_stability_least_damped(NULL), -1))              \
    X(rb_stability_least_damped_lowest, assert_int_equal(rb_stability_least_damped_lowest(NULL, 3), -1)) \
    X(rb_stability_least_damped_below, assert_int_equal(rb_stability_least_damped_below(NULL, 1.0), -1)) \
    X(rb_stability_mode_cutoff, double c; INV(rb_stability_mode_cutoff(NULL, &F.a, 3, &c, NULL));   \
      INV(rb_stability_mode_cutoff(&F.p, NULL, 3, &c, NULL)); INV(rb_stability_mode_cutoff(&F.p, &F.a, 3, NULL, NULL))) \
    X(rb_stability_effective_inertia, assert_true(isnan(rb_stability_effective_inertia(NULL))))      \
    X(rb_stability_sample_time, double T = rb_stability_sample_time(NULL); assert_true(isnan(T) || T == 0)) \
    X(rb_stability_largest_g3, double g; INV(rb_stability_largest_g3(NULL, &F.a, 1, &g, NULL));      \
      INV(rb_stability_largest_g3(&F.p, NULL, 1, &g, NULL)); INV(rb_stability_largest_g3(&F.p, &F.a, 1, NULL, NULL))) \
    X(rb_plant_create, rb_plant *pl = NULL; INV(rb_plant_create(NULL, &F.a, &pl, NULL));       \
      INV(rb_plant_create(&F.p, NULL, &pl, NULL)); INV(rb_plant_create(&F.p, &F.a, NULL, NULL)); assert_null(pl)) \
    X(rb_plant_destroy, rb_plant_destroy(NULL))                                                      \
    X(rb_plant_size, int a, b, c; rb_plant_size(NULL, &a, &b, &c); rb_plant_size(F.plant, NULL, NULL, NULL)) \
    X(rb_plant_matrix, assert_null(rb_plant_matrix(NULL, 'A')))                                      \
    X(rb_plant_state_name, assert_null(rb_plant_state_name(NULL, 0)))                                \
    X(rb_plant_input_name, (void)rb_plant_input_name(0))                                             \
    X(rb_plant_output_name, (void)rb_plant_output_name(0))                                           \
    X(rb_tune_gain_name, (void)rb_tune_gain_name(RB_TUNE_MEF_G1))                                    \
    X(rb_tune_gain_from_name, assert_int_equal(rb_tune_gain_from_name(NULL), -1))                    \
    X(rb_tune_objective_name, (void)rb_tune_objective_name(RB_TUNE_DAMPING))                         \
    X(rb_tune_algorithm_name, (void)rb_tune_algorithm_name(RB_TUNE_COBYLA))                          \
    X(rb_tune_create, rb_tune *t = NULL; INV(rb_tune_create(NULL, &F.a, &t, NULL)); INV(rb_tune_create(&F.p, NULL, &t, NULL)); \
      INV(rb_tune_create(&F.p, &F.a, NULL, NULL)); assert_null(t))                                   \
    X(rb_tune_destroy, rb_tune_destroy(NULL))                                                        \
    X(rb_tune_add_gain, INV(rb_tune_add_gain(NULL, RB_TUNE_MEF_G1, NULL)))                           \
    X(rb_tune_set_bounds, INV(rb_tune_set_bounds(NULL, RB_TUNE_MEF_G1, 0, 1, NULL)))                 \
    X(rb_tune_set_speeds, const double s[1] = {1}; INV(rb_tune_set_speeds(NULL, s, 1, NULL)); INV(rb_tune_set_speeds(F.tune, NULL, 1, NULL))) \
    X(rb_tune_set_objective, INV(rb_tune_set_objective(NULL, RB_TUNE_DAMPING, 3, NULL)))             \
    X(rb_tune_set_algorithm, INV(rb_tune_set_algorithm(NULL, RB_TUNE_COBYLA, NULL)))                 \
    X(rb_tune_set_starts, INV(rb_tune_set_starts(NULL, 1, 1, NULL)))                                 \
    X(rb_tune_set_stopping, INV(rb_tune_set_stopping(NULL, 1e-6, 10, NULL)))                         \
    X(rb_tune_prepare, INV(rb_tune_prepare(NULL, NULL)))                                             \
    X(rb_tune_gain_count, assert_int_equal(rb_tune_gain_count(NULL), 0))                             \
    X(rb_tune_get_gain, rb_tune_gain g; double lo, hi; INV(rb_tune_get_gain(NULL, 0, &g, &lo, &hi))) \
    X(rb_tune_speed_count, assert_int_equal(rb_tune_speed_count(NULL), 0))                           \
    X(rb_tune_start_count, assert_int_equal(rb_tune_start_count(NULL), 0))                           \
    X(rb_tune_start_point, double g[4]; INV(rb_tune_start_point(NULL, 0, g)); INV(rb_tune_start_point(F.tune, 0, NULL))) \
    X(rb_tune_evaluate, double g[4] = {0}; rb_tune_eval ev; INV(rb_tune_evaluate(NULL, g, &ev, NULL, NULL)); \
      INV(rb_tune_evaluate(F.tune, NULL, &ev, NULL, NULL)); INV(rb_tune_evaluate(F.tune, g, NULL, NULL, NULL))) \
    X(rb_tune_edge, double g[1] = {0}, sep; INV(rb_tune_edge(NULL, g, &sep, NULL, NULL));           \
      INV(rb_tune_edge(F.tune, NULL, &sep, NULL, NULL)); INV(rb_tune_edge(F.tune, g, NULL, NULL, NULL))) \
    X(rb_tune_run_start, rb_tune_result r; INV(rb_tune_run_start(NULL, 0, &r, NULL)); INV(rb_tune_run_start(F.tune, 0, NULL, NULL))) \
    X(rb_tune_pick, rb_tune_result r[1], b; memset(r, 0, sizeof r); INV(rb_tune_pick(NULL, r, 1, &b, NULL)); \
      INV(rb_tune_pick(F.tune, NULL, 1, &b, NULL)); INV(rb_tune_pick(F.tune, r, 1, NULL, NULL)))     \
    X(rb_tune_run, rb_tune_result b; INV(rb_tune_run(NULL, NULL, NULL, &b, NULL)); INV(rb_tune_run(F.tune, NULL, NULL, NULL, NULL))) \
    X(rb_params_section_at, double a = 0, b = 0, c = 0, d = 0, e = 0;                                 \
      rb_params_section_at(NULL, 0.1, &a, &b, &c, &d, &e);                                             \
      rb_params_section_at(&F.p, 0.1, NULL, NULL, NULL, NULL, NULL))                                   \
    X(rb_params_beam_inertia, double ib = rb_params_beam_inertia(NULL); assert_true(ib == 0 || isnan(ib))) \
    X(rb_run_metrics_options_default, rb_run_metrics_options_default(NULL))                        \
    X(rb_run_metrics_create, rb_run_metrics_options mo; rb_run_metrics_options_default(&mo);        \
      rb_run_metrics *rm = NULL; INV(rb_run_metrics_create(NULL, &rm, NULL)); assert_null(rm);       \
      INV(rb_run_metrics_create(&mo, NULL, NULL)))                                                  \
    X(rb_run_metrics_destroy, rb_run_metrics_destroy(NULL))                                          \
    X(rb_run_metrics_sample, assert_int_not_equal(rb_run_metrics_sample(NULL, NULL), 0))             \
    X(rb_run_metrics_get, rb_run_summary rs; INV(rb_run_metrics_get(NULL, &rs, NULL)))               \
    X(rb_dist_check, INV(rb_dist_check(NULL, NULL)))                                                 \
    X(rb_dist_quantile, assert_true(isnan(rb_dist_quantile(NULL, 0.5))))                             \
    X(rb_normal_quantile, assert_true(isnan(rb_normal_quantile(NAN))))                               \
    X(rb_sample_draw, double sv[1]; rb_dist sd = {0};                                                \
      INV(rb_sample_draw((rb_design)0, 1, 0, NULL, 1, sv, NULL));                                    \
      INV(rb_sample_draw((rb_design)0, 1, 0, &sd, 1, NULL, NULL)))                                   \
    X(rb_model_properties_path, assert_null(rb_model_properties_path(NULL)))                           \
    X(rb_model_torque_path, assert_null(rb_model_torque_path(NULL)))                                   \
    X(rb_stop_reason_name, assert_non_null(rb_stop_reason_name((rb_stop_reason)0)))                    \
    X(rb_plant_reduce, rb_plant *pl = NULL; INV(rb_plant_reduce(NULL, &F.a, 2, 1, &pl, NULL));        \
      INV(rb_plant_reduce(&F.p, NULL, 2, 1, &pl, NULL)); INV(rb_plant_reduce(&F.p, &F.a, 2, 1, NULL, NULL))) \
    X(rb_plant_freqresp, const double w[1] = {1.0}; double re[64], im[64];                             \
      INV(rb_plant_freqresp(NULL, 1, w, re, im, NULL)); INV(rb_plant_freqresp(F.plant, 1, NULL, re, im, NULL)); \
      (void)rb_plant_freqresp(F.plant, 1, w, NULL, NULL, NULL)) /* re, im optional */                  \
    X(rb_locus_create, rb_locus *l = NULL; const double v[2] = {0, 1};                                \
      INV(rb_locus_create(NULL, NULL, v, 2, 2, &l, NULL));                                            \
      INV(rb_locus_create(locus_setup, NULL, NULL, 2, 2, &l, NULL));                                  \
      INV(rb_locus_create(locus_setup, NULL, v, 2, 2, NULL, NULL)))                                   \
    X(rb_locus_destroy, rb_locus_destroy(NULL))                                                        \
    X(rb_locus_point_count, assert_int_equal(rb_locus_point_count(NULL), 0))                          \
    X(rb_locus_mode_count, assert_int_equal(rb_locus_mode_count(NULL), 0))                            \
    X(rb_locus_get, double v, re, im; rb_verdict vd; INV(rb_locus_get(NULL, 0, 0, &v, &re, &im, &vd)); \
      rb_locus *l = NULL; const double vals[2] = {0, 1};                                               \
      assert_int_equal(rb_locus_create(locus_setup, NULL, vals, 2, 2, &l, NULL), RB_OK);              \
      assert_int_equal(rb_locus_get(l, 0, 0, NULL, NULL, NULL, NULL), RB_OK); /* outputs optional */   \
      rb_locus_destroy(l))                                                                             \
    X(rb_locus_crossing_count, assert_int_equal(rb_locus_crossing_count(NULL), 0))                    \
    X(rb_locus_crossing, double v; int up; INV(rb_locus_crossing(NULL, 0, &v, &up)))                   \
    X(rb_locus_crossing_mode, double re, im; int br; INV(rb_locus_crossing_mode(NULL, 0, &br, &re, &im))) \
    X(rb_locus_mac, assert_true(isnan(rb_locus_mac(NULL, 0, 0))))                                      \
    X(rb_loop_name, assert_non_null(rb_loop_name(RB_LOOP_OPEN)))                                       \
    X(rb_freqresp_create, rb_freqresp *f = NULL; INV(rb_freqresp_create(NULL, &F.a, RB_LOOP_OPEN, &f, NULL)); \
      INV(rb_freqresp_create(&F.p, NULL, RB_LOOP_OPEN, &f, NULL));                                     \
      INV(rb_freqresp_create(&F.p, &F.a, RB_LOOP_OPEN, NULL, NULL)))                                   \
    X(rb_freqresp_destroy, rb_freqresp_destroy(NULL))                                                  \
    X(rb_freqresp_loop, (void)rb_freqresp_loop(NULL))                                                  \
    X(rb_freqresp_state_count, assert_int_equal(rb_freqresp_state_count(NULL), 0))                    \
    X(rb_freqresp_input_count, assert_true(rb_freqresp_input_count() > 0))                             \
    X(rb_freqresp_output_count, assert_true(rb_freqresp_output_count() > 0))                           \
    X(rb_freqresp_input_name, assert_null(rb_freqresp_input_name(-1)))                                 \
    X(rb_freqresp_output_name, assert_null(rb_freqresp_output_name(-1)))                               \
    X(rb_freqresp_input_index, assert_int_equal(rb_freqresp_input_index(NULL), -1))                    \
    X(rb_freqresp_output_index, assert_int_equal(rb_freqresp_output_index(NULL), -1))                  \
    X(rb_freqresp_eval, const double w[1] = {1.0}; double re[64], im[64], mg[64], ph[64]; int u[64];   \
      INV(rb_freqresp_eval(NULL, 1, w, re, im, mg, ph, u, NULL));                                      \
      rb_freqresp *f = NULL;                                                                           \
      assert_int_equal(rb_freqresp_create(&F.p, &F.a, RB_LOOP_OPEN, &f, NULL), RB_OK);                 \
      INV(rb_freqresp_eval(f, 1, NULL, re, im, mg, ph, u, NULL)); rb_freqresp_destroy(f))              \
    X(rb_oscillation_about_drift, const double ot[2] = {0, 1}; double om, oa;                          \
      INV(rb_oscillation_about_drift(NULL, ot, 2, 0, 1, &om, &oa, NULL)); assert_true(isnan(om));      \
      INV(rb_oscillation_about_drift(ot, NULL, 2, 0, 1, &om, &oa, NULL));                              \
      assert_int_equal(rb_oscillation_about_drift(ot, ot, 2, 0, 1, NULL, NULL, NULL), RB_OK))          \
    X(rb_paper_kind_name, assert_null(rb_paper_kind_name(RB_PAPER_KINDS)))                             \
    X(rb_paper_options_default, rb_paper_options_default(NULL, 1.0))                                   \
    X(rb_paper_create, rb_paper_options po; rb_paper_options_default(&po, F.p.beam.length);            \
      rb_paper *ps = NULL; INV(rb_paper_create(NULL, &po, &ps, NULL)); assert_null(ps);                \
      INV(rb_paper_create(&F.p, NULL, &ps, NULL)); INV(rb_paper_create(&F.p, &po, NULL, NULL)))        \
    X(rb_paper_destroy, rb_paper_destroy(NULL))                                                        \
    X(rb_paper_frequencies, INV(rb_paper_frequencies(NULL, NULL)))                                     \
    X(rb_paper_analyse_speed, INV(rb_paper_analyse_speed(NULL, 0, NULL)))                              \
    X(rb_paper_tune_speed, INV(rb_paper_tune_speed(NULL, 0, NULL)))                                    \
    X(rb_paper_set_cancel, INV(rb_paper_set_cancel(NULL, NULL, NULL)))                                 \
    X(rb_paper_simulate_case, INV(rb_paper_simulate_case(NULL, 0, RB_PAPER_CASE_1, NULL, NULL, NULL))) \
    X(rb_paper_run, INV(rb_paper_run(NULL, NULL, NULL, NULL)))                                         \
    X(rb_paper_get_case, rb_paper_case pc; INV(rb_paper_get_case(NULL, 0, RB_PAPER_CASE_1, &pc));      \
      rb_paper_options po; rb_paper_options_default(&po, F.p.beam.length); rb_paper *ps = NULL;        \
      assert_int_equal(rb_paper_create(&F.p, &po, &ps, NULL), RB_OK);                                  \
      INV(rb_paper_get_case(ps, 0, RB_PAPER_CASE_1, NULL)); rb_paper_destroy(ps))                      \
    X(rb_paper_tip, long pr = 7; assert_null(rb_paper_tip(NULL, 0, RB_PAPER_CASE_1, &pr));             \
      assert_int_equal(pr, 0))                                                                         \
    X(rb_paper_get_speed, rb_paper_speed_result psr; INV(rb_paper_get_speed(NULL, 0, &psr)))           \
    X(rb_paper_get_frequency, double pw = 0; INV(rb_paper_get_frequency(NULL, RB_HUB_CLAMPED, 0, 0, 0, &pw)); \
      assert_true(isnan(pw)))

#define DEFINE_CASE(name, ...)                                                                       \
    static void null_##name(void **state)                                                            \
    {                                                                                                \
        (void)state;                                                                                 \
        __VA_ARGS__;                                                                                 \
    }
CASES(DEFINE_CASE)

#define NAME_OF(name, ...) #name,
static const char *const covered[] = {CASES(NAME_OF)};

/* every "rb_xxx(" that starts a declaration in the header has an entry in CASES */
static void test_header_covered(void **state)
{
    (void)state;
    FILE *f = fopen(ROTBEAM_TEST_DATA "/../../include/rotbeam.h", "r");
    assert_non_null(f);
    char line[1024];
    int missing = 0, found = 0;
    while (fgets(line, sizeof line, f)) {
        if (line[0] == ' ' || line[0] == '*' || line[0] == '/' || line[0] == '#' || strncmp(line, "typedef", 7) == 0)
            continue;
        char *p = strstr(line, "rb_");
        for (; p; p = strstr(p + 1, "rb_")) {
            size_t n = strspn(p, "abcdefghijklmnopqrstuvwxyz0123456789_");
            if (p[n] != '(' || (p > line && (p[-1] == '_' || p[-1] == '(')))
                continue;
            found++;
            int ok = 0;
            for (size_t k = 0; k < sizeof covered / sizeof covered[0]; k++)
                ok |= strlen(covered[k]) == n && strncmp(covered[k], p, n) == 0;
            if (!ok) {
                print_error("%.*s is declared in rotbeam.h but has no NULL case\n", (int)n, p);
                missing++;
            }
            break;
        }
    }
    fclose(f);
    assert_true(found > 50);
    assert_int_equal(missing, 0); /* adding a function to the header means adding its case */
}

#define UNIT_OF(name, ...) cmocka_unit_test(null_##name),
int main(void)
{
    const struct CMUnitTest tests[] = {CASES(UNIT_OF) cmocka_unit_test(test_header_covered)};
    return cmocka_run_group_tests(tests, setup, teardown);
}
