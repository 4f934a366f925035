/*
 * Hub motion profiles ([motion] profile):
 *   constant: alpha' = W, alpha = W t
 *   spinup:   alpha'(t) = (W/T) [t - (T/2pi) sin(2 pi t/T)] for t < T, W after (Kane et al.),
 *             alpha''(t) = (W/T) [1 - cos(2 pi t/T)],
 *             alpha(t)   = (W/T) [t^2/2 + (T/2pi)^2 (cos(2 pi t/T) - 1)], alpha(T) = W T/2
 *   torque:   free hub, tau(t) constant or linearly interpolated in a table (held constant
 *             beyond its ends).
 */
#include <math.h>

#include "dynamics/dynamics.h"

void rb_motion_prescribed(const rb_sim_options *o, double t, rb_hub_state *h)
{
    const double W = o->speed;
    if (o->profile == RB_MOTION_SPINUP) {
        const double T = o->spinup_time;
        if (t < T) {
            const double c = 2.0 * M_PI / T, k = T / (2.0 * M_PI);
            h->speed = W / T * (t - k * sin(c * t));
            h->accel = W / T * (1.0 - cos(c * t));
            h->angle = W / T * (0.5 * t * t + k * k * (cos(c * t) - 1.0));
        } else {
            h->speed = W;
            h->accel = 0.0;
            h->angle = 0.5 * W * T + W * (t - T);
        }
        return;
    }
    h->speed = W;
    h->accel = 0.0;
    h->angle = W * t;
}

double rb_motion_torque(const rb_sim_options *o, double t)
{
    if (!o->torque_t || o->torque_n < 2) return o->torque;
    const double *x = o->torque_t, *y = o->torque_v;
    const int n = o->torque_n;
    if (t <= x[0]) return y[0];
    if (t >= x[n - 1]) return y[n - 1];
    int lo = 0, hi = n - 1; /* bisection: x[lo] <= t < x[hi] */
    while (hi - lo > 1) {
        const int mid = (lo + hi) / 2;
        if (x[mid] <= t) lo = mid;
        else hi = mid;
    }
    return y[lo] + (y[hi] - y[lo]) * (t - x[lo]) / (x[hi] - x[lo]);
}

void rb_dyn_hub(const rb_dyn *d, double t, const double *q, const double *w, const double *a, rb_hub_state *h)
{
    if (d->has_hub) {
        h->angle = q[d->oa];
        h->speed = w[d->oa];
        h->accel = a ? a[d->oa] : 0.0;
    } else {
        rb_motion_prescribed(&d->o, t, h);
    }
}
