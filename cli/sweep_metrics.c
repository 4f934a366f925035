/* The simulation metrics of rotbeam sweep (see sweep_metrics.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sweep_metrics.h"

void sweep_sim_metrics_init(sweep_sim_metrics *m, double late_from, double tol)
{
    memset(m, 0, sizeof *m);
    m->late_from = late_from;
    m->tol = tol;
    m->settle_at = NAN;
    m->first_t = NAN;
}

/* Settling against F times the peak: keeps the samples whose |tip| is larger than that of every
 * later sample (a stack, |tip| strictly decreasing from the bottom). The last sample above the
 * final threshold is one of them: every later sample is at or below the threshold, so below it. */
static int settle_push(sweep_sim_metrics *m, double t, double v)
{
    if (m->nstack > 0)
        m->stack[m->nstack - 1].next_t = t; /* the top is always the previous sample */
    while (m->nstack > 0 && m->stack[m->nstack - 1].v <= v)
        m->nstack--;
    if (m->nstack == m->capstack) {
        long cap = m->capstack ? 2 * m->capstack : 64;
        sweep_settle_entry *s = realloc(m->stack, (size_t)cap * sizeof *s);
        if (!s)
            return -1;
        m->stack = s;
        m->capstack = cap;
    }
    m->stack[m->nstack].v = v;
    m->stack[m->nstack].next_t = INFINITY;
    m->nstack++;
    return 0;
}

int sweep_sim_metrics_sample(void *user, const rb_sample *s)
{
    sweep_sim_metrics *m = user;
    double tip = fabs(s->tip_deflection), torque = fabs(s->hub_torque);

    if (m->samples++ == 0)
        m->first_t = s->t;
    m->tip_max = fmax(m->tip_max, tip);
    if (s->t >= m->late_from)
        m->tip_max_late = fmax(m->tip_max_late, tip);
    m->peak_torque = fmax(m->peak_torque, torque);
    if (m->want_window && s->t >= m->window_a - m->tol && s->t <= m->window_b + m->tol) {
        m->tip_max_window = m->window_samples++ ? fmax(m->tip_max_window, tip) : tip;
    }
    if (m->want_settle) {
        if (m->settle_ref > 0) {
            if (tip > m->settle_fraction * m->settle_ref) {
                m->above = 1;
            } else if (m->above || isnan(m->settle_at)) {
                m->settle_at = s->t;
                m->above = 0;
            }
        } else if (settle_push(m, s->t, tip) != 0) {
            m->nomem = 1;
            return 1;
        }
    }
    return 0;
}

double sweep_sim_metrics_settling_time(const sweep_sim_metrics *m)
{
    if (m->samples == 0)
        return INFINITY;
    if (m->settle_ref > 0)
        return m->above || isnan(m->settle_at) ? INFINITY : m->settle_at;
    {
        double threshold = m->settle_fraction * m->stack[0].v; /* the bottom is the peak */
        for (long k = m->nstack - 1; k >= 0; k--)
            if (m->stack[k].v > threshold)
                return m->stack[k].next_t; /* the sample after the last one above */
        return m->first_t; /* never above: a run at rest */
    }
}

void sweep_sim_metrics_release(sweep_sim_metrics *m)
{
    free(m->stack);
    m->stack = NULL;
    m->nstack = m->capstack = 0;
}

double sweep_output_time(double t, double step)
{
    char buf[40];
    double r;
    if (!isfinite(t))
        return t;
    snprintf(buf, sizeof buf, "%.15g", t);
    r = strtod(buf, NULL);
    return fabs(r - t) <= 1e-9 * step ? r : t;
}
