/*
 * Root shear force and bending moment from the reactions at the clamped DOFs (NOTES.md):
 * the rows of the unconstrained transverse equation at the root node, which only element 0
 * touches, evaluated with the current accelerations:
 *   r_a = sum_b [m v'' + (a_R m + b_R k) v' + (k + W^2 (k_g - k_1)) v]_ab + g c_v,a
 *         + (2W C_vu u' + g C_vu u)_a - f_a
 * for a = (v_0, theta_0), with f the external load at the root: the piezo pair applies -M_a
 * there (and +M_a at the patch end). The support's force on the beam is r; then
 * S0 = EI v'''(0) = r_v0 and M0 = EI v''(0) = -r_theta0 (a static tip force P gives S0 = -P,
 * M0 = P L, so that S0 R - M0 = -P (R + L), the torque the hub applies to the beam).
 * This converges like the frequencies, unlike v''' of one element.
 */
#include "dynamics/dynamics.h"

void rb_dyn_root_forces(const rb_dyn *d, double t, const double *q, const double *w, const double *a,
                        const rb_dyn_held *u, double *S0, double *M0)
{
    const rb_fe *fe = d->fe;
    rb_hub_state h;
    rb_dyn_hub(d, t, q, w, a, &h);
    const double b = h.speed, g = h.accel;
    const double ra = d->fe->damping_mass, rk = d->fe->damping_stiffness;
    const double *v = q + d->ov, *vd = w + d->ov, *va = a + d->ov;
    double r[2];
    for (int i = 0; i < 2; i++) {
        double s = g * d->cv0[i];
        for (int j = 2; j < 4; j++) {
            const int dof = j - 2; /* node 1: v_1, theta_1 are the first two transverse DOFs */
            const double m = d->m0[4 * i + j], k = d->k0[4 * i + j], kg = d->kg0[4 * i + j];
            s += m * va[dof] + (ra * m + rk * k) * vd[dof] + (k + b * b * (kg - d->m10[4 * i + j])) * v[dof];
        }
        if (d->has_u) {
            /* local axial DOFs of element 0: [u_0 = 0, u_1] */
            const double u1 = q[d->ou], ud1 = w[d->ou];
            s += rb_fe_cuv(fe, 0)[4 * 1 + i] * (2.0 * b * ud1 + g * u1);
        }
        r[i] = s;
    }
    if (d->ppf) r[1] += rb_dyn_piezo_moment(d, q, u); /* minus the external -M_a at the root */
    *S0 = r[0];
    *M0 = -r[1];
}

/*
 * The exact torque of the hub on the beam (docs/equations.md, "Root reactions"). The hub row is
 * dH/dt = tau with H = I_h alpha' + H_b, H_b = m_a alpha' + C_v v' - u'^T C_uv v + v'^T C_vu u
 * the beam's part (m_a = I_b + u^T M_u u + 2 K_u2 u + v^T (K_v1 - K_g) v). The hub alone turns by
 * I_h alpha'' = tau - tau_b, so tau_b = dH_b/dt = hub_load - I_h alpha'', with hub_load the hub
 * row without the applied torque (rb_dyn_output_quantities, the same sums as rb_dyn_residual):
 *   tau_b = m_a alpha'' + m_a' alpha' + C_v v'' - u''^T C_uv v + v''^T C_vu u.
 * To first order in the deflection this is S0 R - M0 (plus alpha'^2 phi^T K_v1 v in the linear model,
 * phi the rigid rotation R + x).
 */
double rb_dyn_root_torque(const rb_dyn *d, double hub_load, double accel)
{
    return hub_load - d->fe->Ih * accel;
}
