/*
 * Root shear force and bending moment from the reactions at the clamped DOFs (NOTES.md):
 * the rows of the unconstrained transverse equation at the root node, which only element 0
 * touches, evaluated with the current accelerations:
 *   r_a = sum_b [m_v v'' + (k_v + b^2 (k_g - m_v)) v]_ab + g c_v,a + (2b C_vu u' + g C_vu u)_a
 * for a = (v_0, theta_0). The support's force on the beam is r; then S0 = EI v'''(0) = r_v0
 * and M0 = EI v''(0) = -r_theta0 (a static tip force P gives S0 = -P, M0 = P L, so that
 * S0 R - M0 = -P (R + L), the torque the hub applies to the beam).
 * This converges like the frequencies, unlike v''' of one element.
 */
#include "dynamics/dynamics.h"
#include "fe/element.h"

void rb_dyn_root_forces(const rb_dyn *d, double t, const double *q, const double *w, const double *a,
                        double *S0, double *M0)
{
    const rb_fe *fe = d->fe;
    rb_hub_state h;
    rb_dyn_hub(d, t, q, w, a, &h);
    const double b = h.speed, g = h.accel, l = rb_fe_length(fe, 0);
    double m[16], k[16], kg[16] = {0}, cv[4];
    rb_elem_mass_transverse(fe->rhoA, l, m);
    rb_elem_stiffness_transverse(fe->EI, l, k);
    if (d->o.model != RB_MODEL_LINEAR) rb_elem_geometric_stiffness(fe->rhoA, fe->R, fe->L, 0.0, l, kg);
    rb_elem_hub_coupling(fe->rhoA, fe->R, 0.0, l, cv);
    const double *v = q + d->ov, *va = a + d->ov;
    double r[2];
    for (int i = 0; i < 2; i++) {
        double s = g * cv[i];
        for (int j = 2; j < 4; j++) {
            const int dof = j - 2; /* node 1: v_1, theta_1 are the first two transverse DOFs */
            s += m[4 * i + j] * va[dof] + (k[4 * i + j] + b * b * (kg[4 * i + j] - m[4 * i + j])) * v[dof];
        }
        if (d->has_u) {
            /* local axial DOFs of element 0: [u_0 = 0, u_1] */
            const double u1 = q[d->ou], ud1 = w[d->ou];
            s += rb_fe_cuv(fe, 0)[4 * 1 + i] * (2.0 * b * ud1 + g * u1);
        }
        r[i] = s;
    }
    *S0 = r[0];
    *M0 = -r[1];
}
