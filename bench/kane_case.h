/* kane_case.h — the time-domain benchmark case shared by bench_sim and bench_arkode: the spin-up
 * beam of Kane, Ryan & Banerjee (1987), rho A = 1.2 kg/m, EA = 2.8e7 N, EI = 1.4e4 N m^2, R = 0,
 * full model, spin-up to 6 rad/s in 15 s, 20 s, output every 0.1 s. */
#ifndef ROTBEAM_BENCH_KANE_CASE_H
#define ROTBEAM_BENCH_KANE_CASE_H

#include "rotbeam.h"

static inline rb_params kane(int n)
{
    rb_params p;
    rb_params_default(&p);
    p.beam.length = 10.0;
    p.beam.density = 3000.0;
    p.beam.area = 4e-4; /* rho A = 1.2 kg/m, EA = 2.8e7 N */
    p.beam.youngs_modulus = 7e10;
    p.beam.second_moment = 2e-7; /* EI = 1.4e4 N m^2 */
    p.hub.radius = 0.0;
    p.elements = n;
    return p;
}

static inline rb_sim_options kane_options(rb_solver_method m, double rtol, double atol)
{
    rb_sim_options o;
    rb_sim_options_default(&o);
    o.model = RB_MODEL_FULL;
    o.profile = RB_MOTION_SPINUP;
    o.speed = 6.0;
    o.spinup_time = 15.0;
    o.duration = 20.0;
    o.step = 0.1;
    o.rtol = rtol;
    o.atol = atol;
    o.method = m;
    return o;
}

#endif
