/*
 * The digital controller (control.sample_time = T > 0), one module for the simulation loop
 * (sim.c) and the sampled-data analyses (src/control/sampled_stability.c, freqresp_sampled.c),
 * so both run the same controller: the sample (rb_digital_command: measured just before any
 * update at t_k), the zero-order-hold PPF filter (rb_ppf_discretise, rb_digital_filter_step), the
 * delay D = m T + delta of the actuation after each sample (rb_digital_delay_split) and the hold
 * with its queue of commands not yet applied (rb_digital_update).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "dynamics/dynamics.h"

rb_status rb_digital_init(rb_digital *c, const rb_dyn *d, double eps, rb_error *err)
{
    memset(c, 0, sizeof *c);
    c->on = d->sampled;
    c->eps = eps;
    c->cap = 1;
    if (c->on) {
        const rb_control_options *o = &d->o.control;
        c->T = o->sample_time;
        c->delay = o->delay;
        rb_digital_delay_split(c->T, c->delay, eps, &c->m, &c->delta);
        rb_ppf_discretise(o->ppf_frequency, o->ppf_damping, c->T, c->Phi, c->Gam);
        c->cap = (int)ceil(c->delay / c->T) + 3; /* commands issued, not yet applied */
    }
    c->queue = malloc((size_t)c->cap * sizeof *c->queue);
    if (!c->queue) return rb_error_set(err, RB_ERR_NOMEM, "out of memory (digital controller, %d commands)", c->cap);
    return RB_OK;
}

void rb_digital_release(rb_digital *c)
{
    free(c->queue);
    c->queue = NULL;
}

rb_dyn_held rb_digital_command(const rb_dyn *d, const double xf[2], double t, const double *q, const double *w,
                               const double *a, const rb_dyn_held *u)
{
    rb_dyn_held cmd = {d->mef ? rb_dyn_mef_law(d, t, q, w, a, u) : 0.0, d->G * xf[0]};
    return cmd;
}

double rb_digital_next_event(const rb_digital *c)
{
    if (!c->on) return INFINITY;
    const double ts = (double)c->k * c->T;
    return c->len ? fmin(ts, c->queue[c->head].t) : ts;
}

/* the sample at t_k: the command from the measurement, the filter update, the command queued
   for t_k + delay (or held at once without a delay); returns 1 when held at once */
static int take_sample(rb_digital *c, const rb_dyn *d, double t, const double *q, const double *w, const double *a)
{
    const rb_digital_cmd cmd = {(double)c->k * c->T + c->delay, rb_digital_command(d, c->xf, t, q, w, a, &c->held)};
    rb_digital_filter_step(c->Phi, c->Gam, c->xf, d->ppf ? q[d->itp] : 0.0);
    c->k++;
    if (c->delay <= c->eps) {
        c->held = cmd.u;
        return 1;
    }
    c->queue[(c->head + c->len) % c->cap] = cmd;
    c->len++;
    return 0;
}

int rb_digital_update(rb_digital *c, const rb_dyn *d, double t, double te, const double *q, const double *w,
                      const double *a)
{
    if (!c->on) return 0;
    int jumped = 0;
    /* sampling first: the measurement sees the state, the accelerations and the held inputs
       just before any update at this instant (the sampled-data analysis assumes the same) */
    if ((double)c->k * c->T <= te + c->eps) jumped = take_sample(c, d, t, q, w, a);
    while (c->len && c->queue[c->head].t <= te + c->eps) { /* actuation */
        c->held = c->queue[c->head].u;
        c->head = (c->head + 1) % c->cap;
        c->len--;
        jumped = 1;
    }
    return jumped;
}

/* e^{A h} (2x2) and the zero-order-hold input column of the PPF filter, from the 3x3 augmented
   exponential exp([A b; 0 0] h) by scaling and squaring of a Taylor series. */
void rb_ppf_discretise(double wf, double xf, double h, double Phi[4], double Gam[2])
{
    double M[9] = {0, 1, 0, -wf * wf, -2 * xf * wf, wf * wf, 0, 0, 0};
    double nrm = 0;
    for (int i = 0; i < 9; i++) {
        M[i] *= h;
        nrm = fmax(nrm, fabs(M[i]));
    }
    int sq = 0;
    while (nrm > 0.25) {
        nrm *= 0.5;
        sq++;
    }
    const double sc = ldexp(1.0, -sq);
    for (int i = 0; i < 9; i++) M[i] *= sc;
    double E[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, T[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, U[9];
    for (int k = 1; k <= 18; k++) { /* T = T M / k, E += T */
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                double v = 0;
                for (int l = 0; l < 3; l++) v += T[3 * i + l] * M[3 * l + j];
                U[3 * i + j] = v / k;
            }
        memcpy(T, U, sizeof T);
        for (int i = 0; i < 9; i++) E[i] += T[i];
    }
    for (int r = 0; r < sq; r++) {
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                double v = 0;
                for (int l = 0; l < 3; l++) v += E[3 * i + l] * E[3 * l + j];
                U[3 * i + j] = v;
            }
        memcpy(E, U, sizeof E);
    }
    Phi[0] = E[0];
    Phi[1] = E[1];
    Phi[2] = E[3];
    Phi[3] = E[4];
    Gam[0] = E[2];
    Gam[1] = E[5];
}


void rb_digital_filter_step(const double Phi[4], const double Gam[2], double xf[2], double y)
{
    const double x0 = Phi[0] * xf[0] + Phi[1] * xf[1] + Gam[0] * y;
    const double x1 = Phi[2] * xf[0] + Phi[3] * xf[1] + Gam[1] * y;
    xf[0] = x0;
    xf[1] = x1;
}

void rb_digital_delay_split(double T, double delay, double eps, long *m, double *delta)
{
    long k = (long)floor(delay / T);
    double r = delay - (double)k * T;
    if (r <= eps) {
        r = 0.0;
    } else if (T - r <= eps) {
        k++;
        r = 0.0;
    }
    *m = k;
    *delta = r;
}
