/*
 * Internal interfaces of the time-domain models (src/dynamics/).
 *
 * Generalized coordinates q in field order: [u (n, full model only)] [v, theta (2n)]
 * [eta (continuous PPF filter only)] [alpha (free hub only)]; velocities w = q'. Prescribed
 * hub motion (constant, spin-up) removes alpha from q: its angle, speed and acceleration are
 * known functions of time. The hub is free for the torque profile and whenever MEF is on
 * (the profile then gives the reference motion).
 * The integrator state is y = [q; w] with the residual
 *     F_q = q' - w,     F_w = R(t, q, w, w')      (Eqs. 44-46, 47-48, see equations.c).
 */
#ifndef RB_DYNAMICS_H
#define RB_DYNAMICS_H

#include "fe/assembly.h"
#include "linalg/bordered.h"
#include "rotbeam.h"

typedef struct rb_dyn {
    const rb_fe *fe;
    rb_sim_options o;
    int has_u, has_hub;   /**< full model; free hub */
    int has_eta;          /**< continuous PPF filter state in q */
    int ppf, mef;         /**< controllers on */
    int sampled;          /**< digital controller (control.sample_time > 0) */
    int nu, nv;           /**< field sizes (nu = 0 without the axial field) */
    int ou, ov, oe, oa;   /**< offsets of u, v, eta, alpha in q */
    int nb, N;            /**< band-block DOFs (u, v, eta), total DOFs */
    int itp;              /**< q index of theta at the patch end */
    double G;             /**< PPF gain g / (S K0^-1 S^T) */
    double m0[16], k0[16], kg0[16], cv0[4]; /**< element 0 (root) matrices for the reactions */
    double m10[16];       /**< element 0 spin softening k_v1 (m0 without rotary inertia) */
    int kd;               /**< half band width of the beam block in band (node-interleaved) order */
    int *band_of;         /**< q index (beam part) -> band index */
    rb_band *Kg;          /**< geometric stiffness used: fe->Kv2, or zero for the linear model */
    rb_band *D;           /**< Kv1 - Kg (Kv1 = Mv unless there is rotary inertia) */
} rb_dyn;

/*
 * rb_dyn is the model: made by rb_dyn_create, read only after that (every function below takes
 * it const and does not write it). What else the equations read is passed in explicitly:
 *   - the digital controller's held inputs (rb_dyn_held; NULL: nothing held, i.e. zero), which
 *     only the run loop (sim.c) and the sampled-data analyses change;
 *   - a workspace (rb_dyn_work) owned by the caller, one per concurrent evaluation.
 */

/** The digital controller's held inputs (zero-order hold between its updates). */
typedef struct rb_dyn_held {
    double tau;    /**< hub torque being held [N m] (MEF on) */
    double moment; /**< piezo moment being held [N m] (PPF on) */
} rb_dyn_held;

/** Scratch vectors of the residual, its partials and the energy for one model. */
typedef struct rb_dyn_work {
    double *t1, *t2, *t3, *t4; /**< length max(nu, nv) + 1 each */
} rb_dyn_work;

/** A workspace for d (NULL when out of memory); free it with rb_dyn_work_destroy (NULL: no-op). */
rb_dyn_work *rb_dyn_work_create(const rb_dyn *d);
void rb_dyn_work_destroy(rb_dyn_work *ws);

/** Hub kinematics at time t: prescribed by the profile, or taken from the state. */
typedef struct rb_hub_state {
    double angle, speed, accel;
} rb_hub_state;

rb_status rb_dyn_create(const rb_fe *fe, const rb_sim_options *o, rb_dyn **out, rb_error *err);
void rb_dyn_destroy(rb_dyn *d);

/* motion.c */
void rb_motion_prescribed(const rb_sim_options *o, double t, rb_hub_state *h);
double rb_motion_torque(const rb_sim_options *o, double t);
void rb_dyn_hub(const rb_dyn *d, double t, const double *q, const double *w, const double *a, rb_hub_state *h);

/* equations.c */
/** r = R(t, q, w, a; u) (N entries), u the held inputs (NULL: zero). Also returns the
    hub-equation value without the applied torque (the torque the motion needs) in *hub_load
    when non-NULL. Writes only r, *hub_load and the workspace ws. */
void rb_dyn_residual(const rb_dyn *d, double t, const double *q, const double *w, const double *a,
                     const rb_dyn_held *u, double *r, double *hub_load, rb_dyn_work *ws);
/** Hamiltonian E = (1/2) w^T M(q) w + V_elastic and angular momentum about the hub axis. */
void rb_dyn_energy(const rb_dyn *d, double t, const double *q, const double *w, double *energy,
                   double *momentum, rb_dyn_work *ws);

/* output_quantities.c */
/** For an output row: the hub load of rb_dyn_residual, the energy and momentum of rb_dyn_energy
    (the same numbers), with the products they share computed once; h: rb_dyn_hub's state at
    (t, q, w, a). Each output may be NULL. */
void rb_dyn_output_quantities(const rb_dyn *d, const rb_hub_state *h, const double *q, const double *w,
                              const double *a, double *hub_load, double *energy, double *momentum,
                              rb_dyn_work *ws);

/* jacobian.c */
/**
 * S = ca dR/dq + cb dR/dw + cm dR/dw' at (t, q, w, a), assembled into the bordered band
 * matrix S (band order). (1, cj, cj^2) gives the Newton matrix of the reduced system,
 * (0, 1, cj) the matrix T of its right-hand side, (0, 0, 1) the mass matrix. R is affine in the
 * held inputs with constant coefficients, so S does not depend on them.
 */
void rb_dyn_partials(const rb_dyn *d, double t, const double *q, const double *w, const double *a,
                     double ca, double cb, double cm, rb_bordered *S, rb_dyn_work *ws);
/** q-order vector -> band order and back. */
void rb_dyn_to_band(const rb_dyn *d, const double *x, double *xb);
void rb_dyn_from_band(const rb_dyn *d, const double *xb, double *x);

/* root_forces.c */
/** S0 = EI v'''(0) and M0 = EI v''(0) from the reactions at the clamped root DOFs. */
void rb_dyn_root_forces(const rb_dyn *d, double t, const double *q, const double *w, const double *a,
                        const rb_dyn_held *u, double *S0, double *M0);
/** The exact torque of the hub on the beam, d/dt of the beam's angular momentum about the hub
    axis, from the hub load (rb_dyn_output_quantities) and the hub acceleration. */
double rb_dyn_root_torque(const rb_dyn *d, double hub_load, double accel);

/* control.c */
/** Piezo moment G eta (continuous filter) or the held digital value [N m]. */
double rb_dyn_piezo_moment(const rb_dyn *d, const double *q, const rb_dyn_held *u);
/** Hub torque applied at (t, q, w, a): table/constant, ideal MEF law, or the held digital value. */
double rb_dyn_hub_torque(const rb_dyn *d, double t, const double *q, const double *w, const double *a,
                         const rb_dyn_held *u);
/** The MEF law of Eq. 51 evaluated at the state (used by the ideal and the digital controller;
    the root reactions see the held piezo moment u->moment of a digital PPF). */
double rb_dyn_mef_law(const rb_dyn *d, double t, const double *q, const double *w, const double *a,
                      const rb_dyn_held *u);
/** Adds ca dtau/dq + cb dtau/dw + cm dtau/da of the ideal MEF law, times -1, into the hub row. */
void rb_dyn_mef_partials(const rb_dyn *d, double t, const double *q, const double *w, const double *a,
                         double ca, double cb, double cm, rb_bordered *S);
/** PPF normalisation S K0^-1 S^T: the rotation at the patch end under a unit moment there. */
rb_status rb_dyn_ppf_compliance(const rb_fe *fe, int itheta, double *c, rb_error *err);

/* digital.c: the digital controller shared by sim.c and the sampled-data analysis */

/** Events (samples, actuations, breakpoints, output times) closer than RB_EVENT_TOL times
    output.duration are simultaneous: an actuation that close to a sampling instant is at it. */
#define RB_EVENT_TOL 1e-12

/** A command of the digital controller: the inputs u to hold from time t on. */
typedef struct rb_digital_cmd {
    double t;
    rb_dyn_held u;
} rb_digital_cmd;

/**
 * The digital controller (control.sample_time = T > 0) of a model: at t_k = k T it measures the
 * state and the accelerations just before any update at t_k, computes the command
 * (rb_digital_command: the MEF law with the inputs held then, the PPF moment G xf[0]), advances
 * the zero-order-hold PPF filter xf with theta(l_p), and holds the command from t_k + delay on.
 * The simulation runs it (rb_digital_next_event, rb_digital_update); the sampled-data analyses
 * take its delay split, filter and command law (src/control/sampled_stability.c).
 */
typedef struct rb_digital {
    int on;                /**< d->sampled: a digital PPF and/or MEF */
    double T, delay, eps;  /**< period, actuation delay, event tolerance [s] */
    long m;                /**< delay = m T + delta, 0 <= delta < T (rb_digital_delay_split) */
    double delta;
    double Phi[4], Gam[2]; /**< the PPF filter over one period (rb_ppf_discretise) */
    long k;                /**< samples taken */
    double xf[2];          /**< filter state [eta, eta'] */
    rb_dyn_held held;      /**< the inputs held now */
    rb_digital_cmd *queue; /**< commands waiting for their actuation (ring of cap) */
    int cap, head, len;
} rb_digital;

/** The controller of d (off unless d->sampled) with event tolerance eps, nothing held, no
    sample taken; release it with rb_digital_release in any case. */
rb_status rb_digital_init(rb_digital *c, const rb_dyn *d, double eps, rb_error *err);
void rb_digital_release(rb_digital *c);
/** The command computed from a measurement at (t, q, w, a) with the inputs u held then and the
    filter state xf (before its update). */
rb_dyn_held rb_digital_command(const rb_dyn *d, const double xf[2], double t, const double *q, const double *w,
                               const double *a, const rb_dyn_held *u);
/** The time of the next sample or actuation (INFINITY: none). */
double rb_digital_next_event(const rb_digital *c);
/** At time t, reached for the event time te: takes the sample due (k T <= te + eps) from (q, w, a),
    then applies the commands due; returns 1 when the held inputs changed (a jump: restart). */
int rb_digital_update(rb_digital *c, const rb_dyn *d, double t, double te, const double *q, const double *w,
                      const double *a);
/**
 * Zero-order-hold discretisation over h of the PPF filter eta'' + 2 xi w eta' + w^2 eta = w^2 y:
 * [eta; eta']_{k+1} = Phi [eta; eta']_k + Gam y_k (Phi row-major 2 x 2).
 */
void rb_ppf_discretise(double wf, double xi, double h, double Phi[4], double Gam[2]);
/** One sample of the discrete filter: xf = Phi xf + Gam y. */
void rb_digital_filter_step(const double Phi[4], const double Gam[2], double xf[2], double y);
/**
 * The delay of the actuation after its sample in whole periods and the rest: delay = m T + delta,
 * 0 <= delta < T; a rest within eps of 0 or of T counts as a whole period (an actuation within
 * the event tolerance eps of a sampling instant is at that instant).
 */
void rb_digital_delay_split(double T, double delay, double eps, long *m, double *delta);
/* initial_state.c */
/** q0, w0 (static pluck at the initial speed, steady stretch, at rest relative to the hub)
    and consistent accelerations a0. */
rb_status rb_dyn_initial_state(const rb_dyn *d, double *q, double *w, double *a, rb_error *err);

#endif
