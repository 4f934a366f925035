/*
 * The digital controller (control.sample_time = T > 0), what the simulation loop (sim.c) and the
 * sampled-data stability analysis (src/control/sampled_stability.c) share, so both run the same
 * controller: the zero-order-hold PPF filter (rb_ppf_discretise, rb_digital_filter_step) and the
 * delay D = m T + delta of the actuation after each sample (rb_digital_delay_split).
 */
#include <math.h>
#include <string.h>

#include "dynamics/dynamics.h"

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

void rb_digital_delay_split(double T, double delay, long *m, double *delta)
{
    const double eps = RB_DELAY_ROUND_TOL * T;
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
