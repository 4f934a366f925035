/*
 * Global finite-element model of the hub-beam system (Section 3): n equal elements, root
 * clamped to the hub (u = v = v' = 0 at x = 0, Eq. 11), so node 0 carries no DOF.
 *
 * DOF numbering (0-based), node k = 1..n at x = k*l:
 *   transverse vector v:  v[2(k-1)] = v_k, v[2(k-1)+1] = theta_k        (nv = 2n, kd = 3)
 *   axial vector u:       u[k-1]    = u_k                                (nu = n,  kd = 1)
 *
 * Global matrices (capital letters in the paper):
 *   Mv (= K_v1), Kv, Kv2   transverse mass, bending and centrifugal stiffness (band)
 *   Mu (= K_u1), Ku        axial mass and stiffness (band)
 *   Ku2                    axial centrifugal load vector (Eq. 30 assembled)
 *   Cv                     hub coupling row (Eq. 34 assembled)
 *   Ib                     beam inertia about the hub axis (Eq. 35 summed)
 *   C_uv                   Coriolis coupling (nu x nv), kept as the 2x4 element blocks and
 *                          applied element by element.
 * The mesh is uniform, or uniform on each side of rb_params.mesh_node (the piezo patch end),
 * or (mesh_at_stations) has a node at every station of the property table.
 * Property tables (fe/sections.h) and the tip body add (docs/equations.md):
 *   Kv1    the spin-softening matrix K_v1: translational mass only (Mv = Kv1 + rotary inertia)
 *   Kvf    flapwise bending stiffness (ei_flapwise); Kvr the sections' rotary inertia matrix
 *          int J N'^T N', whose -W^2 Kvr is the flapwise spin softening of thin sections
 *   tip    m_tip on v_tip (Mv, Kv1) and u_tip (Mu, C_uv), J_tip on theta_tip (Mv); m_tip (R+L)
 *          in Ku2 and Cv, J_tip in Cv; m_tip (R+L)^2 + J_tip in Ib; m_tip (R+L) in F (Kv2).
 */
#ifndef RB_FE_ASSEMBLY_H
#define RB_FE_ASSEMBLY_H

#include "linalg/band.h"
#include "rotbeam.h"

typedef struct rb_fe {
    int n;        /**< elements */
    int nv, nu;   /**< transverse and axial DOF counts */
    double *x;    /**< node positions x_0 = 0 < ... < x_n = L (n + 1) */
    double L, R;  /**< beam length, hub radius */
    double rhoA, EA, EI, Ih;
    rb_band *Mv, *Kv, *Kv2;
    rb_band *Kv1; /**< spin softening (translational mass); == Mv when there is no rotary inertia */
    rb_band *Kvf; /**< flapwise bending stiffness; == Kv when ei_flapwise = ei_inplane */
    rb_band *Kvr; /**< rotary inertia of the sections, int J N'^T N'; NULL when J = 0 */
    rb_band *Mu, *Ku;
    double *Ku2;  /**< nu */
    double *Cv;   /**< nv */
    double *cuv;  /**< element c_uv blocks, 2x4 row-major each (8 n); see rb_fe_cuv */
    double Ib;
    double damping_mass, damping_stiffness; /**< Rayleigh C = a M + b K (of rb_params) */
    double mtip, Jtip;     /**< tip body */
    /** element 0 (the root): mass, spin softening, bending, geometric stiffness, hub coupling,
        for the root reactions */
    double root_mv[16], root_kv1[16], root_kv[16], root_kv2[16], root_cv[4];
} rb_fe;

/** Assembles everything for the parameters (which must already be checked). */
rb_status rb_fe_create(const rb_params *p, rb_fe **out, rb_error *err);
void rb_fe_destroy(rb_fe *fe);

/** Element e's c_uv block (2x4 row-major). */
static inline const double *rb_fe_cuv(const rb_fe *fe, int e) { return fe->cuv + 8 * (size_t)e; }
/** Length of element e. */
static inline double rb_fe_length(const rb_fe *fe, int e) { return fe->x[e + 1] - fe->x[e]; }
/** *out = *p with a node at the piezo patch end: mesh_node = lp, after checking 0 < lp < L
    (RB_ERR_RANGE naming ppf.patch_length otherwise). out may be p. */
rb_status rb_fe_patch_params(const rb_params *p, double lp, rb_params *out, rb_error *err);
/** Index of the node at position x (within 1e-12 L), or -1. */
int rb_fe_node_at(const rb_fe *fe, double x);

/** Global DOF indices of element e (0-based): transverse dv[4], axial du[2]; -1 = clamped. */
void rb_fe_element_dofs(int e, int dv[4], int du[2]);

/** out_u = C_uv v  (length nu). */
void rb_fe_cuv_apply(const rb_fe *fe, const double *v, double *out_u);
/** out_v = C_vu u = C_uv^T u  (length nv). */
void rb_fe_cvu_apply(const rb_fe *fe, const double *u, double *out_v);
/** The bilinear forms f[k] = p[k]^T C_uv r[k], k < npairs (p[k] of length nu, r[k] of nv), in
 *  one pass over the elements. */
void rb_fe_cuv_forms(const rb_fe *fe, const double *const *p, const double *const *r, int npairs, double *f);

#endif
