/*
 * rotbeam.h — the public contract of librotbeam.
 *
 * Dynamics and vibration control of a flexible Euler–Bernoulli beam on a rotating hub,
 * after Yang, Jiang & Chen, J. Sound Vib. 274 (2004) (“the paper”).
 *
 * Conventions
 *  - SI units everywhere (kg, m, s, N, rad).
 *  - Every function that can fail returns an rb_status (0 = RB_OK, negative = error) and,
 *    when given a non-NULL rb_error*, fills it with a one-line human readable message.
 *  - Handles are opaque, made by *_create and released by *_destroy; destroy(NULL) is a no-op.
 *  - NULL: a NULL handle or pointer argument that a call needs is refused with RB_ERR_INVALID
 *    by a call returning rb_status, ignored by a void call, and answered with 0, -1 (an index),
 *    NaN or NULL by a getter; never a crash. Optional pointers (documented "NULL allowed") are
 *    skipped. tests/test_null_safety.c checks this for every function of this header.
 *  - The library never prints, never exits and keeps no mutable global state: independent
 *    handles may be used from different threads at the same time.
 */
#ifndef ROTBEAM_H
#define ROTBEAM_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Everything declared in this header is the exported API of the shared librotbeam.so; the
 * library is compiled with -fvisibility=hidden, so nothing else is (tests/check_exports.py). */
#if defined(__GNUC__)
#pragma GCC visibility push(default)
#endif

#define ROTBEAM_VERSION_MAJOR 0
#define ROTBEAM_VERSION_MINOR 1
#define ROTBEAM_VERSION_PATCH 0
#define ROTBEAM_VERSION_STRING "0.1.0"

/** Run-time version string, e.g. "0.1.0". */
const char *rb_version(void);

/* ------------------------------------------------------------------------------------------ */
/* Status codes                                                                               */
/* ------------------------------------------------------------------------------------------ */

#define RB_STATUS_LIST(X)                                                                    \
    X(RB_OK, 0, "success")                                                                   \
    X(RB_ERR_NOMEM, -1, "out of memory")                                                     \
    X(RB_ERR_INVALID, -2, "invalid argument")                                                \
    X(RB_ERR_RANGE, -3, "value out of range")                                                \
    X(RB_ERR_PARSE, -4, "syntax error")                                                      \
    X(RB_ERR_UNKNOWN_KEY, -5, "unknown section or key")                                      \
    X(RB_ERR_IO, -6, "input/output error")                                                   \
    X(RB_ERR_LAPACK, -7, "linear algebra failure")                                           \
    X(RB_ERR_NOCONV, -8, "no convergence")                                                   \
    X(RB_ERR_UNSUPPORTED, -9, "unsupported combination of options")                          \
    X(RB_ERR_CANCELLED, -10, "cancelled by the caller")                                      \
    X(RB_ERR_SOLVER, -11, "time integration failed")                                         \
    X(RB_ERR_NONFINITE, -12, "non-finite value in the state")                                \
    X(RB_ERR_SINGULAR, -13, "singular closed-loop mass matrix")

typedef enum rb_status {
#define RB_STATUS_ENUM_(name, value, text) name = value,
    RB_STATUS_LIST(RB_STATUS_ENUM_)
#undef RB_STATUS_ENUM_
} rb_status;

/** "RB_ERR_RANGE" etc.; "RB_UNKNOWN_STATUS" for values not in the list. */
const char *rb_status_name(rb_status s);
/** A short generic text for the code ("value out of range"). */
const char *rb_status_text(rb_status s);

#define RB_ERROR_MESSAGE_SIZE 512

/** Filled by failing calls: the status and one line naming what went wrong and where. */
typedef struct rb_error {
    rb_status status;
    char message[RB_ERROR_MESSAGE_SIZE];
} rb_error;

/* ------------------------------------------------------------------------------------------ */
/* Defaults and tolerances: the one place they are written. The key table of model files       */
/* (rb_model_key_info), rb_sim_options_default, rb_control_options_default, the integrator,    */
/* the stability verdict and rb_tune all use these names.                                      */
/* ------------------------------------------------------------------------------------------ */

#define RB_DEFAULT_SPEED 1.0          /**< motion.speed [rad/s] */
#define RB_DEFAULT_SPINUP_TIME 15.0   /**< motion.spinup_time [s] */
#define RB_DEFAULT_RTOL 1e-6          /**< solver.rtol */
#define RB_DEFAULT_ATOL 1e-8          /**< solver.atol */
#define RB_DEFAULT_MAX_STEPS 500000   /**< solver.max_steps (also what max_steps <= 0 means) */
#define RB_DEFAULT_DURATION 10.0      /**< output.duration [s] */
#define RB_DEFAULT_STEP 0.01          /**< output.step [s] */
#define RB_DEFAULT_PPF_GAIN 1.0       /**< ppf.gain: the paper's "maximum" dimensionless gain */
#define RB_DEFAULT_PPF_DAMPING 0.02   /**< ppf.damping: xi_f of the paper */
#define RB_DEFAULT_PPF_FREQUENCY 4.30 /**< ppf.frequency [rad/s]: first clamped mode of Table 1 */
#define RB_DEFAULT_PATCH_FRACTION 0.1 /**< ppf.patch_length when not set: this times beam.length */
/** Stability verdict: an eigenvalue counts as on the imaginary axis when
    |Re lambda| <= RB_STABILITY_AXIS_TOL |lambda| + RB_STABILITY_ABS_TOL w_ref, with
    w_ref = 1 / rb_params_time_scale; to the right of that it is unstable. rb_tune's stability
    constraint is the same test. */
#define RB_STABILITY_AXIS_TOL 1e-7
#define RB_STABILITY_ABS_TOL 1e-9

/* ------------------------------------------------------------------------------------------ */
/* Physical parameters (a plain struct the user may fill directly)                             */
/* ------------------------------------------------------------------------------------------ */

typedef struct rb_beam_params {
    double density;        /**< rho [kg/m^3], > 0 */
    double youngs_modulus; /**< E [N/m^2], > 0 */
    double area;           /**< A [m^2], > 0 */
    double second_moment;  /**< I [m^4], bending about the hub axis (in-plane bending), > 0 */
    double length;         /**< L [m], > 0 */
} rb_beam_params;

typedef struct rb_hub_params {
    double inertia; /**< I_h [kg m^2], >= 0 */
    double radius;  /**< R [m], >= 0 */
} rb_hub_params;

/** Most stations a spanwise property table may have. */
#define RB_MAX_STATIONS 256

/**
 * Spanwise section properties (beam.properties): values at stations, interpolated linearly in
 * between. A fixed-capacity array, so that rb_params stays a plain value that is copied with
 * '=' (sweeps and tuning threads copy it). n = 0: the uniform beam of rb_beam_params.
 * With a table, only beam.length of rb_beam_params is used (it must equal the last station).
 */
typedef struct rb_section_table {
    int n;                                  /**< stations: 0 (no table) or 2..RB_MAX_STATIONS */
    double station[RB_MAX_STATIONS];        /**< x [m] from the root: 0 = first < ... < last = L */
    double mass[RB_MAX_STATIONS];           /**< mass per length [kg/m], > 0 */
    double ei_inplane[RB_MAX_STATIONS];     /**< bending stiffness in the plane of rotation [N m^2], > 0 */
    double ei_flapwise[RB_MAX_STATIONS];    /**< bending stiffness out of the plane [N m^2], > 0 */
    double ea[RB_MAX_STATIONS];             /**< axial stiffness [N], > 0 */
    double rotary_inertia[RB_MAX_STATIONS]; /**< mass moment per length about the bending axis [kg m], >= 0 */
} rb_section_table;

/** A rigid body at the tip: a point mass with a rotary inertia. */
typedef struct rb_tip_params {
    double mass;    /**< m_tip [kg], >= 0 */
    double inertia; /**< J_tip [kg m^2] about the axis through the tip parallel to the hub axis, >= 0 */
} rb_tip_params;

typedef struct rb_params {
    rb_beam_params beam;
    rb_hub_params hub;
    int elements;     /**< number of finite elements, 1..100000 (equal, unless mesh_node is set) */
    double mesh_node; /**< [m] a position 0 < x < L that must be a node (the piezo patch end); the
                           mesh is then uniform on each side of it. 0: one uniform mesh */
    double damping_mass;      /**< Rayleigh damping of the beam C = a M + b K: a [1/s], >= 0 */
    double damping_stiffness; /**< b [s], >= 0 */
    rb_tip_params tip;        /**< tip mass and inertia (0, 0: none) */
    int mesh_at_stations;     /**< 1: a node at every station of the table (elements is then at
                                   least the number of table intervals, and the remaining
                                   elements split the longest intervals) */
    rb_section_table sections; /**< spanwise property table (sections.n = 0: uniform beam) */
} rb_params;

/** The paper's Table 1 system (with the errata of NOTES.md) and 20 elements. */
void rb_params_default(rb_params *p);
/** Checks every field against its physical range. */
rb_status rb_params_check(const rb_params *p, rb_error *err);
/** Mass per length [kg/m], in-plane and flapwise bending stiffness [N m^2], axial stiffness [N]
    and rotary inertia per length [kg m] at x (table interpolated linearly, or the uniform
    beam: rho A, E I, E I, E A, 0). NULL arguments allowed for values not wanted. */
void rb_params_section_at(const rb_params *p, double x, double *mass, double *ei_inplane,
                          double *ei_flapwise, double *ea, double *rotary_inertia);
/** I_b [kg m^2]: the rigid-body inertia of beam and tip body about the hub axis,
    int m (R+x)^2 dx + int J dx + m_tip (R+L)^2 + J_tip (NaN for NULL). */
double rb_params_beam_inertia(const rb_params *p);

/* ------------------------------------------------------------------------------------------ */
/* Model files: INI ([beam], [hub], [mesh]) and "section.key=value" overrides                  */
/* ------------------------------------------------------------------------------------------ */

typedef struct rb_model rb_model;

/** A model holding the built-in defaults (Table 1). */
rb_status rb_model_create(rb_model **out, rb_error *err);
void rb_model_destroy(rb_model *m);

/** Reads an INI model file on top of what the model holds. Errors name file, line and key. */
rb_status rb_model_read_ini(rb_model *m, const char *path, rb_error *err);
/** Applies one "section.key=value" assignment (as given to --set). */
rb_status rb_model_set(rb_model *m, const char *assignment, rb_error *err);
/**
 * Sets one key. `origin` and `line` only serve the error message
 * (e.g. origin "model.ini", line 12; or origin "--set beam.length=2", line 0).
 */
rb_status rb_model_set_key(rb_model *m, const char *section, const char *key, const char *value,
                           const char *origin, int line, rb_error *err);
/** Resolves the model (width/height to A and I, cross-checks) into plain parameters. */
rb_status rb_model_params(const rb_model *m, rb_params *out, rb_error *err);
/** The file of beam.properties as it was opened (absolute, or relative to the current
    directory); NULL without a table. Valid until the model is destroyed or the key set again. */
const char *rb_model_properties_path(const rb_model *m);
/** The file of motion.torque_file as it was opened (absolute, or relative to the current
    directory: a relative name in a model file starts from that file's directory); NULL without a
    table. Valid until the model is destroyed or the key set again. */
const char *rb_model_torque_path(const rb_model *m);

/** Description of one model key, for help texts and the README reference. */
typedef struct rb_key_info {
    const char *section;  /**< "beam" */
    const char *key;      /**< "density" */
    const char *unit;     /**< "kg/m^3" */
    const char *range;    /**< "> 0" */
    const char *doc;      /**< one line */
    double default_value; /**< Table 1 value (NaN when the key has no fixed default: a path, or a
                               value derived from other keys such as ppf.patch_length); the word
                               index of a choice, 0 or 1 for a boolean */
    const char *type;     /**< "real", "integer", "boolean", "choice" or "path" */
    const char *choices;  /**< a choice's words, "full|simplified|linear" (value = index of the
                               word); NULL for the other types */
    const char *default_text; /**< the default as written in a file for booleans and choices
                                   ("full", "false"); NULL for the other types (see
                                   default_value) */
} rb_key_info;
int rb_model_key_count(void);
/** Fills info for key i in 0..rb_model_key_count()-1. */
rb_status rb_model_key_info(int i, rb_key_info *info);

/* ------------------------------------------------------------------------------------------ */
/* Natural frequencies against rotation speed                                                 */
/* ------------------------------------------------------------------------------------------ */

typedef enum rb_hub_bc {
    RB_HUB_CLAMPED = 0, /**< hub turns at the prescribed constant speed */
    RB_HUB_FREE = 1     /**< hub angle is a DOF (inertia I_h + I_b), linearised about steady spin */
} rb_hub_bc;

typedef enum rb_plane {
    RB_PLANE_INPLANE = 0, /**< bending in the plane of rotation: K_v + W^2 (K_v2 - K_v1) */
    RB_PLANE_FLAPWISE = 1 /**< out-of-plane bending: K_v + W^2 K_v2 (no spin softening) */
} rb_plane;

/**
 * The one model enum, of model.type, the simulation and the modal analysis (numbered as the
 * words of model.type). The modal analysis takes all three (full: with the gyroscopic
 * Coriolis coupling of the axial field; linear: simplified without K_v2).
 */
typedef enum rb_dyn_model {
    RB_MODEL_FULL = 0,       /**< axial u + transverse v + hub, Eqs. 44-46 */
    RB_MODEL_SIMPLIFIED = 1, /**< transverse v + hub, Eqs. 47-48 */
    RB_MODEL_LINEAR = 2      /**< simplified without the geometric stiffness K_v2 */
} rb_dyn_model;

typedef enum rb_field { RB_FIELD_TRANSVERSE = 0, RB_FIELD_AXIAL = 1 } rb_field;

typedef struct rb_modal_options {
    rb_hub_bc hub;
    rb_plane plane;
    rb_dyn_model model; /**< RB_MODEL_SIMPLIFIED or RB_MODEL_FULL */
    int count; /**< number of modes wanted, >= 1 */
} rb_modal_options;

/** clamped, in-plane, simplified, 5 modes. */
void rb_modal_options_default(rb_modal_options *o);

/**
 * A modal "plan": the finite-element matrices are assembled once in rb_modal_create and
 * every rb_modal_solve reuses them (the shape of FFTW's plan/execute).
 */
typedef struct rb_modal rb_modal;

rb_status rb_modal_create(const rb_params *p, const rb_modal_options *o, rb_modal **out, rb_error *err);
void rb_modal_destroy(rb_modal *m);

/** Number of generalized coordinates of a mode shape (the layout is described in docs/). */
int rb_modal_shape_size(const rb_modal *m);

/**
 * Natural frequencies at hub speed `speed` [rad/s], ascending.
 *  omega[count]           frequencies [rad/s]
 *  axial_fraction[count]  share of the mode's kinetic energy in the axial field (NULL allowed)
 *  shapes[count*size]     mass-normalised real mode shapes (NULL allowed; for the gyroscopic
 *                         full model: the real part after rotating the largest entry to real)
 */
rb_status rb_modal_solve(rb_modal *m, double speed, double *omega, double *axial_fraction,
                         double *shapes, rb_error *err);

/** Called between speeds with the fraction done in [0,1]; a non-zero return cancels. */
typedef int (*rb_progress_fn)(void *user, double fraction);

/** One point of a Campbell diagram. */
typedef struct rb_mode_point {
    double speed;          /**< hub speed [rad/s] */
    int mode;              /**< 1-based rank by frequency at this speed */
    double omega;          /**< natural frequency [rad/s] */
    int branch;            /**< 1-based branch number, kept across speeds by the MAC */
    double mac;            /**< MAC with the matched mode of the previous speed (1 at the first) */
    int ambiguous;         /**< 1 when the MAC match is not clear-cut */
    rb_field field;        /**< mostly axial or mostly transverse */
    double axial_fraction; /**< share of kinetic energy in the axial field */
} rb_mode_point;

typedef struct rb_campbell rb_campbell;

/** Sweeps the speeds in the given order and tracks branches from one speed to the next. */
rb_status rb_campbell_create(const rb_params *p, const rb_modal_options *o, const double *speeds,
                              int nspeeds, rb_progress_fn progress, void *user, rb_campbell **out,
                              rb_error *err);
void rb_campbell_destroy(rb_campbell *c);
int rb_campbell_speed_count(const rb_campbell *c);
int rb_campbell_mode_count(const rb_campbell *c);
rb_status rb_campbell_get(const rb_campbell *c, int ispeed, int imode, rb_mode_point *out);

/* ---- mode shapes of a Campbell diagram (src/modal/mode_shape.c) ---- */

/** How a mode shape was scaled. */
typedef enum rb_shape_scale {
    RB_SHAPE_TIP = 0, /**< unit tip deflection v(L) = 1 (the rule) */
    RB_SHAPE_MAX = 1  /**< |v(L)| < 1e-6 max |v|: a tip node at rest; largest nodal v = +1 instead */
} rb_shape_scale;

/**
 * As rb_campbell_create, and keeps the mode shape of every point (count x (elements + 1) nodes
 * per speed, with the same branch numbers): read them with rb_campbell_shape. Memory grows as
 * speeds x count x DOFs x 16 bytes; more than 2^27 stored entries is refused (RB_ERR_RANGE).
 */
rb_status rb_campbell_create_shapes(const rb_params *p, const rb_modal_options *o,
                                     const double *speeds, int nspeeds, rb_progress_fn progress,
                                     void *user, rb_campbell **out, rb_error *err);
/** 1 when c keeps mode shapes (rb_campbell_create_shapes), else 0 (also for NULL). */
int rb_campbell_has_shapes(const rb_campbell *c);
/** Number of mesh nodes (elements + 1, the clamped root node 0 included); 0 for NULL. */
int rb_campbell_node_count(const rb_campbell *c);
/** Position x [m] of node i from the root (0 = root, L = tip); NaN when out of range or NULL. */
double rb_campbell_node_position(const rb_campbell *c, int i);

/**
 * The shape of point (ispeed, imode): deflection v [-] and slope theta = dv/dx [1/m] at every node
 * (rb_campbell_node_count entries each; either may be NULL), scaled to unit tip deflection
 * (see rb_shape_scale; scale may be NULL). Sign: v(L) = +1 fixes it.
 *  - clamped hub, simplified model: the real eigenvector of (K_W, M_v).
 *  - free hub: the transverse part of [v; alpha]; hub_angle (NULL allowed) receives alpha [rad
 *    per m of tip deflection], with alpha = -C_v v / (I_h + I_b); NaN for a clamped hub.
 *  - full model: the complex eigenvector divided by its (complex) tip deflection; v and theta are
 *    its real parts (the transverse motion is in phase: the imaginary parts vanish to round-off),
 *    the axial part is in quadrature (rb_campbell_shape_axial).
 * RB_ERR_UNSUPPORTED when c keeps no shapes, RB_ERR_RANGE for indices out of range.
 */
rb_status rb_campbell_shape(const rb_campbell *c, int ispeed, int imode, double *deflection,
                            double *slope, double *hub_angle, rb_shape_scale *scale);
/**
 * The same at n positions x[i] in [0, L] (e.g. the stations of a property table), through the
 * cubic Hermite interpolant of the element that holds each position (exact at the nodes).
 */
rb_status rb_campbell_shape_at(const rb_campbell *c, int ispeed, int imode, int n, const double *x,
                               double *deflection, double *slope);
/**
 * Full model only: the axial displacement u at every node per m of tip deflection, in phase with
 * v (in_phase) and a quarter period ahead (quadrature: Im of the normalised complex shape);
 * either may be NULL. RB_ERR_UNSUPPORTED for the simplified model or without shapes.
 */
rb_status rb_campbell_shape_axial(const rb_campbell *c, int ispeed, int imode, double *in_phase,
                                  double *quadrature);

/* ---- crossings of branches with the lines omega = n Omega (src/modal/crossings.c) ---- */

/** One crossing of a branch with the n-th harmonic of the hub speed. */
typedef struct rb_crossing {
    double speed;  /**< Omega* [rad/s], refined: |omega_b(Omega*) - n Omega*| to ~1e-10 relative */
    double omega;  /**< omega_b(Omega*) [rad/s] (= n Omega* to the tolerance) */
    int mode;      /**< rank of the branch's mode at Omega* */
    int branch;    /**< branch number, as in the Campbell diagram */
    int harmonic;  /**< n */
    int ambiguous; /**< 1 when the branch match at either bracketing speed was not clear-cut */
} rb_crossing;

typedef struct rb_crossings rb_crossings;

/**
 * Every crossing of a branch of c with a line omega = n Omega, n in harmonics[nh] (1..1000):
 * a sign change of g(Omega) = omega_b(Omega) - n Omega between consecutive speeds of c at which
 * branch b is present (or g = 0 at a speed), refined by an Illinois (regula falsi) iteration on
 * the modal problem of c solved at trial speeds, the branch followed there by the MAC with its
 * shape at the bracketing speeds. A branch that crosses a line twice between two computed speeds
 * shows no sign change: use a speed step small against the branch's curvature. Sorted by speed.
 */
rb_status rb_campbell_crossings(const rb_campbell *c, const int *harmonics, int nh,
                                rb_crossings **out, rb_error *err);
void rb_crossings_destroy(rb_crossings *x);
int rb_crossings_count(const rb_crossings *x);
rb_status rb_crossings_get(const rb_crossings *x, int i, rb_crossing *out);

/* ---- ElastoDyn blade mode-shape polynomials (src/modal/polyfit.c, elastodyn.c) ---- */

#define RB_POLY_TERMS 5 /**< coefficients of x^2 .. x^6 */

/**
 * Equality-constrained weighted least squares (LAPACK dgglse): the c[0..4] of
 * p(x) = sum_k c[k] x^(k+2) that minimise sum_i w[i] (p(x[i]) - y[i])^2 subject to
 * sum_k c[k] = 1 (p(1) = 1). n >= RB_POLY_TERMS samples with distinct x, w > 0 (w NULL: all 1).
 * rms (NULL allowed) receives sqrt(sum w (p - y)^2 / sum w).
 */
rb_status rb_polyfit_shape(int n, const double *x, const double *y, const double *w,
                           double c[RB_POLY_TERMS], double *rms, rb_error *err);

/** One fitted mode. */
typedef struct rb_mode_poly {
    double coeff[RB_POLY_TERMS]; /**< x^2 .. x^6, summing to 1 */
    double omega;                /**< the mode's frequency [rad/s] at the speed */
    double rms;                  /**< sqrt(int_0^1 (p - phi)^2 dx), phi scaled to phi(1) = 1 */
    double max_error;            /**< max |p - phi| at the samples */
} rb_mode_poly;

/** The three shapes ElastoDyn takes: first two flapwise modes and the first in-plane (edge). */
typedef struct rb_elastodyn_shapes {
    rb_mode_poly flap1, flap2, edge1;
} rb_elastodyn_shapes;

/**
 * Mode shapes for ElastoDyn at hub speed `speed` [rad/s]: clamped hub, simplified model, flapwise
 * (RB_PLANE_FLAPWISE) modes 1 and 2 and in-plane mode 1, each scaled to unit tip deflection and
 * fitted by rb_polyfit_shape in x = (span position) / L, sampled at 7 Gauss points per element
 * with the Gauss weights: the fit minimises int_0^1 (p - phi)^2 dx exactly (phi is cubic per
 * element, 7 points integrate degree 13). See docs/mode-shapes.md.
 */
rb_status rb_elastodyn_fit(const rb_params *p, double speed, rb_elastodyn_shapes *out,
                           rb_error *err);

/** sqrt(rho A L^4 / (E I)) [s]: multiply a frequency or speed by it to get omega-bar or lambda.
    With a property table, rho A and E I are the span means of mass_per_length and ei_inplane. */
double rb_params_time_scale(const rb_params *p);


/* ------------------------------------------------------------------------------------------ */
/* Time-domain simulation                                                                     */
/* ------------------------------------------------------------------------------------------ */


typedef enum rb_motion_profile {
    RB_MOTION_CONSTANT = 0, /**< prescribed hub speed = speed */
    RB_MOTION_SPINUP = 1,   /**< prescribed smooth spin-up to speed in spinup_time */
    RB_MOTION_TORQUE = 2    /**< free hub driven by a torque (constant or table) */
} rb_motion_profile;

/** Vibration control (Eqs. 49-52); the structural damping is in rb_params. */
typedef struct rb_control_options {
    int ppf_enabled;          /**< positive position feedback through a root piezo pair */
    double ppf_gain;          /**< dimensionless g: G = g / (S K0^-1 S^T), stable for g < 1 at rest */
    double ppf_damping;       /**< filter damping ratio xi_f */
    double ppf_frequency;     /**< filter frequency omega_f [rad/s] */
    double ppf_patch_length;  /**< l_p [m]: the patch spans 0 .. l_p (a node is placed there) */
    int mef_enabled;          /**< momentum exchange feedback through the hub motor (hub free) */
    double mef_g1, mef_g2, mef_g3; /**< Eq. 51 gains [N m/rad], [N m s/rad], [-] */
    double sample_time;       /**< [s] 0: ideal continuous controller; > 0: digital, zero-order hold */
    double delay;             /**< [s] measurement-to-actuation delay of the digital controller */
} rb_control_options;

/** PPF off (gain 1, xi_f 0.02, omega_f 4.30 rad/s, patch L/10 when enabled), MEF off, ideal. */
void rb_control_options_default(rb_control_options *c, double beam_length);

/** Time integrator ([solver] method). */
typedef enum rb_solver_method {
    RB_METHOD_RADAU = 0, /**< 3-stage Radau IIA, order 5, L-stable, error-controlled (the default) */
    RB_METHOD_BDF = 1    /**< SUNDIALS IDA, variable-step BDF of order <= 2 */
} rb_solver_method;

/** Smallest solver.rtol that solver.method = radau accepts. */
#define RB_RADAU_RTOL_MIN 1e-12

typedef struct rb_sim_options {
    rb_dyn_model model;
    rb_motion_profile profile;
    double speed;           /**< [rad/s] constant speed, final spin-up speed, or initial speed (torque) */
    double spinup_time;     /**< T [s] of the spin-up profile, > 0 */
    double torque;          /**< [N m] constant hub torque (profile torque without a table) */
    const double *torque_t; /**< optional table: times [s], strictly increasing (NULL: constant) */
    const double *torque_v; /**< table values [N m] */
    int torque_n;           /**< table length (>= 2 when given) */
    double tip_deflection;  /**< [m] initial static pluck at the tip (0: undeformed) */
    double rtol, atol;      /**< integrator tolerances */
    double duration;        /**< [s] end time */
    double step;            /**< [s] output sampling interval */
    long max_steps;         /**< step limit per output interval (or controller event); <= 0: RB_DEFAULT_MAX_STEPS */
    rb_control_options control;
    rb_solver_method method; /**< time integrator */
} rb_sim_options;

/** full model, constant speed 1 rad/s, spin-up 15 s, no pluck, rtol 1e-6, atol 1e-8, 10 s, 0.01 s,
    no control (rb_control_options_default with the Table 1 length). */
void rb_sim_options_default(rb_sim_options *o);
/** Checks ranges and consistency of the options. */
rb_status rb_sim_options_check(const rb_sim_options *o, rb_error *err);

/** One output row. Quantities not defined for a model (tip_axial of the simplified) are 0. */
typedef struct rb_sample {
    double t;                /**< [s] */
    double tip_deflection;   /**< v(L) [m], positive in the direction of positive rotation */
    double tip_axial;        /**< u(L) [m] (full model) */
    double hub_angle;        /**< hub angle [rad] */
    double hub_speed;        /**< hub speed [rad/s] */
    double hub_acceleration; /**< hub angular acceleration [rad/s^2] */
    double hub_torque;       /**< [N m] applied (free hub) or required (prescribed motion) */
    double root_shear;       /**< S0 = EI v'''(0) [N], from the reactions at the clamped DOFs */
    double root_moment;      /**< M0 = EI v''(0) [N m], from the reactions */
    double energy;           /**< [J] the Hamiltonian T + V_elastic - (1/2) W^2 v^T K_v2 v */
    double angular_momentum; /**< [kg m^2/s] about the hub axis */
    double ppf_moment;       /**< [N m] piezo moment G eta applied at the patch end (and -G eta at the root) */
    double filter_state;     /**< eta, the PPF filter output [rad] */
    double mef_torque;       /**< [N m] the MEF part of the hub torque */
    double root_torque;      /**< [N m] the torque of the hub on the beam, exact: d/dt of the beam's
                                  angular momentum about the hub axis (root_shear R - root_moment is it
                                  to first order in the deflection only; docs/equations.md) */
} rb_sample;

/** Called at every output time; a non-zero return stops the run (RB_ERR_CANCELLED). */
typedef int (*rb_sample_fn)(void *user, const rb_sample *s);

/** Why a run ended (apart from the status: a run that stops early returns an error status too). */
typedef enum rb_stop_reason {
    RB_STOP_NONE = 0,      /**< not run yet, or failed before integrating (see the status) */
    RB_STOP_DONE,          /**< reached output.duration */
    RB_STOP_STEP_LIMIT,    /**< solver.max_steps steps within one output interval */
    RB_STOP_STEP_COLLAPSE, /**< the step size collapsed (repeated Newton or error-test failures) */
    RB_STOP_CANCELLED,     /**< the sample or progress callback asked to stop */
    RB_STOP_UNSTABLE,      /**< non-finite state: the motion diverged (an unstable controller or model) */
    RB_STOP_FAILED         /**< another failure (singular matrix, integrator set-up) */
} rb_stop_reason;

/** "done", "step limit", "step-size collapse", "cancelled", "unstable", "failed", "none"; "unknown". */
const char *rb_stop_reason_name(rb_stop_reason r);

#define RB_STOP_DETAIL_SIZE 200

typedef struct rb_sim_stats {
    long steps, residual_evals, jacobian_evals, newton_iters, newton_fails, error_test_fails;
    double t_reached; /**< last time the integrator reached */
    long factorizations; /**< Newton-matrix factorizations (Radau: one real + one complex band LU each) */
    double wall_ms;      /**< wall time of rb_sim_run [ms] */
    rb_stop_reason stop_reason;
    char stop_detail[RB_STOP_DETAIL_SIZE]; /**< the reason in words, without the time ("" when done) */
} rb_sim_stats;

typedef struct rb_sim rb_sim;

rb_status rb_sim_create(const rb_params *p, const rb_sim_options *o, rb_sim **out, rb_error *err);
void rb_sim_destroy(rb_sim *s);
/**
 * Integrates from t = 0 to duration, calling sample() at t = 0, step, 2 step, ... and at the end.
 * On failure (RB_ERR_SOLVER, RB_ERR_NONFINITE) every row reached was already delivered and
 * err names the time reached and the reason.
 */
rb_status rb_sim_run(rb_sim *s, rb_sample_fn sample, void *user, rb_progress_fn progress, void *puser,
                     rb_error *err);
void rb_sim_get_stats(const rb_sim *s, rb_sim_stats *st);

/**
 * An output time t (rb_sample.t, near k * step) as it is reported (the CSV of rotbeam simulate,
 * the Python package): t rounded to 15 significant digits, which removes the binary noise of
 * products like 3 * 0.1 = 0.30000000000000004 (reported 0.3), kept only when the rounding moves
 * t by at most 1e-9 |step|; otherwise t itself. Non-finite t is returned as it is.
 */
double rb_sim_output_time(double t, double step);

/**
 * The simulation options held by a model: [model], [motion], [initial], [solver], [output],
 * [ppf], [mef], [control] and the Rayleigh damping of [beam], every key that was not set at its
 * default (those of rb_sim_options_default; ppf.patch_length defaults to beam.length / 10 of
 * the model). Checks output.step <= output.duration, 0 < ppf.patch_length < beam.length and
 * control.delay > 0 only with control.sample_time > 0, with messages naming the keys and where
 * they were set, then rb_sim_options_check. The torque table of motion.torque_file (torque_t,
 * torque_v, torque_n; NULL/0 without one) points into the model: valid until the model is
 * destroyed or motion.torque_file is set again. Unlike rb_model_params it does not check the
 * physical keys; call both.
 */
rb_status rb_model_sim_options(const rb_model *m, rb_sim_options *out, rb_error *err);


/* ------------------------------------------------------------------------------------------ */
/* Linearisation and closed-loop stability                                                    */
/* ------------------------------------------------------------------------------------------ */

/**
 * What a linear analysis (stability, plant, reduce, freqresp, locus, tune) needs besides the
 * physical system of rb_params: the model type, the operating point (steady spin at `speed`,
 * hub prescribed or free) and the controllers. None of a run's settings (profile, pluck,
 * tolerances, duration, output step) enter an analysis.
 *
 * Digital controller (control.sample_time = T > 0): the delay D = m T + delta, 0 <= delta < T,
 * with delta rounded to 0 (and m up by one where delta is near T) when it is within
 * RB_DELAY_ROUND_TOL T of a whole number of periods; the analyses and the simulation apply the
 * same rule, so an actuation at such a delay happens at a sampling instant, just after the
 * measurement there. The rule depends on T alone, not on any run setting.
 */
typedef struct rb_analysis_options {
    rb_dyn_model model;         /**< of the linearised equations */
    double speed;               /**< [rad/s] steady hub speed of the operating point, finite */
    rb_hub_bc hub;              /**< RB_HUB_CLAMPED: the hub turns at speed (prescribed);
                                     RB_HUB_FREE: the hub angle is a DOF (a torque-driven hub).
                                     With MEF on the hub is free in either case */
    rb_control_options control; /**< the controllers of the loop */
} rb_analysis_options;

/** A delay within this many sample periods of a whole number of periods counts as that number. */
#define RB_DELAY_ROUND_TOL 1e-6

/** full model, 1 rad/s, hub prescribed, no control (rb_control_options_default, Table 1 length):
    the operating point of rb_sim_options_default. */
void rb_analysis_options_default(rb_analysis_options *a);
/** Checks ranges and consistency (messages name the model-file keys). */
rb_status rb_analysis_options_check(const rb_analysis_options *a, rb_error *err);
/** The operating point of a run: its model, its (final) speed, a hub free with
    motion.profile = torque and prescribed otherwise, its controllers. */
void rb_sim_options_analysis(const rb_sim_options *o, rb_analysis_options *a);
/** The analysis options held by a model: rb_model_sim_options (with its checks of every key),
    then rb_sim_options_analysis. */
rb_status rb_model_analysis_options(const rb_model *m, rb_analysis_options *out, rb_error *err);

typedef enum rb_verdict {
    RB_STABLE = 0,   /**< every eigenvalue strictly in the left half plane */
    RB_MARGINAL = 1, /**< eigenvalues on the imaginary axis (within tolerance), none to the right */
    RB_UNSTABLE = 2  /**< at least one eigenvalue in the right half plane */
} rb_verdict;

/** "stable", "marginal", "unstable". */
const char *rb_verdict_name(rb_verdict v);

typedef struct rb_eigenvalue {
    double re, im;        /**< the eigenvalue lambda [1/s] (im >= 0: one per conjugate pair) */
    double frequency;     /**< |lambda| [rad/s] */
    double damping_ratio; /**< -re / |lambda| (1 for a real negative eigenvalue, 0 on the axis) */
    int rigid;            /**< |lambda| ~ 0: the rigid-body hub rotation */
} rb_eigenvalue;

typedef struct rb_stability rb_stability;

/**
 * Linearises plant + controllers about the steady spin at a->speed (rb_sim_options_analysis:
 * the final speed of a spin-up) and computes the closed-loop eigenvalues. Ideal controllers: the eigenvalues lambda
 * of the continuous loop. A digital controller (control.sample_time = T > 0): the eigenvalues z
 * of the sampled-data loop's one-period map (zero-order hold, PPF filter discretised as in the
 * simulation, delay), reported as lambda = ln(z) / T (frequencies folded into [0, pi/T]; z = 0
 * of pure delay states left out: at most n_u (m+1) eigenvalues, the smallest, inside the
 * round-off radius of a zero eigenvalue of the delay line, relative to the norm of the map), so that Re lambda < 0 <=> |z| < 1 (see docs/equations.md).
 * Returns RB_ERR_SINGULAR when the closed-loop mass matrix of an ideal MEF loop is singular
 * (g3 exactly on the effective-inertia bound).
 */
rb_status rb_stability_create(const rb_params *p, const rb_analysis_options *a, rb_stability **out,
                               rb_error *err);
void rb_stability_destroy(rb_stability *s);
/** Number of eigenvalues with im >= 0, sorted by frequency. */
int rb_stability_count(const rb_stability *s);
rb_status rb_stability_get(const rb_stability *s, int i, rb_eigenvalue *out);
rb_verdict rb_stability_verdict(const rb_stability *s);
/** Index of the least damped non-rigid eigenvalue (-1 if none). */
int rb_stability_least_damped(const rb_stability *s);
/**
 * Index of the least damped among the k lowest-frequency non-rigid eigenvalues (a conjugate
 * pair or a real eigenvalue counts as one; -1 if none or k < 1): the measure rb_tune judges
 * (K = modes). Without structural damping the high finite-element modes sit on the imaginary
 * axis whatever the controller, so rb_stability_least_damped is decided by them.
 */
int rb_stability_least_damped_lowest(const rb_stability *s, int k);
/** Largest K that rb_stability_mode_cutoff resolves (larger K are taken as this). */
#define RB_STABILITY_CUTOFF_MAX 1000
/**
 * The cut-off frequency [rad/s] below which the closed-loop eigenvalues of (p, a) are "the K
 * lowest modes": the geometric middle of the gap between the K-th and (K+1)-th open-loop modes
 * (the rigid hub when MEF frees it, at 0; the PPF filter at omega_f; the undamped beam modes,
 * free hub with MEF, else clamped, of a's model at a's speed); half the (K+1)-th when the K-th
 * is the rigid hub; +inf when there are only K. Fixed by the open loop, it does not switch where
 * two real roots merge into a pair (a count of eigenvalues does). RB_ERR_RANGE for k < 1.
 */
rb_status rb_stability_mode_cutoff(const rb_params *p, const rb_analysis_options *a, int k, double *cutoff,
                                   rb_error *err);
/** Index of the least damped non-rigid eigenvalue with frequency below cutoff (-1 if none or
    cutoff <= 0): with rb_stability_mode_cutoff, the damping of the K lowest modes that
    `stability --modes`, sweep's lowest_damping, `tune` and `paper` report. */
int rb_stability_least_damped_below(const rb_stability *s, double cutoff);
/**
 * Effective hub inertia of the closed loop [kg m^2]: the Schur complement of the closed-loop
 * mass matrix on the hub DOF (I_h + I_b - (1 + g3) C_v M^-1 C_v^T for the ideal MEF loop);
 * NaN when the hub is not a DOF.
 */
double rb_stability_effective_inertia(const rb_stability *s);
/** The sample time T of a sampled-data analysis (eigenvalues ln(z) / T), 0 for an ideal loop. */
double rb_stability_sample_time(const rb_stability *s);

/**
 * The largest MEF gain g3 in [0, g3_max] for which the closed loop of a (all other gains as
 * given; ideal, or the sampled-data loop of a digital controller) is not unstable, by bisection
 * on the eigenvalue verdict of rb_stability_create to a relative 1e-6. When the loop is unstable
 * already at g3 = 0 there is none: *g3 = NaN and RB_OK (a finding, not an error).
 */
rb_status rb_stability_largest_g3(const rb_params *p, const rb_analysis_options *a, double g3_max, double *g3,
                                  rb_error *err);

/** Linear plant x' = A x + B u, y = C x + D u (open loop, hub free, no controllers). */
typedef struct rb_plant rb_plant;

/**
 * Linearises the plant about the steady spin at a->speed with the hub free; inputs
 * u = (hub torque [N m], piezo moment [N m] at the patch end of a->control.ppf_patch_length),
 * outputs y = (tip deflection [m], piezo sensor theta(l_p) [rad], root torque S0 R - M0 [N m]).
 * States are the generalized coordinates q and their rates.
 */
rb_status rb_plant_create(const rb_params *p, const rb_analysis_options *a, rb_plant **out, rb_error *err);
void rb_plant_destroy(rb_plant *pl);
/** Dimensions: states, inputs (2), outputs (3). */
void rb_plant_size(const rb_plant *pl, int *nx, int *nu, int *ny);
/** Row-major matrix 'A' (nx x nx), 'B' (nx x nu), 'C' (ny x nx) or 'D' (ny x nu); NULL otherwise. */
const double *rb_plant_matrix(const rb_plant *pl, char which);
/** Name of state i ("v_3", "theta_3", "u_2", "alpha", "dv_3/dt", ...), input i, output i. */
const char *rb_plant_state_name(const rb_plant *pl, int i);
const char *rb_plant_input_name(int i);
const char *rb_plant_output_name(int i);

/**
 * A modal reduced model of the open-loop plant of rb_plant_create (same inputs and outputs):
 * the rigid-body rotation of the free hub and the `modes` lowest flexible modes of the undamped
 * plant at a->speed (1 .. N - 1), states x = [eta; eta'] (names "eta_rigid", "eta_k", ...), the
 * velocity terms (damping, Coriolis) projected on the modes. static_correction != 0 adds the
 * truncated modes' quasi-static response to D (exact DC response of the beam outputs).
 * RB_ERR_UNSUPPORTED when the plant has a non-positive flexible stiffness (unstable speed).
 */
rb_status rb_plant_reduce(const rb_params *p, const rb_analysis_options *a, int modes, int static_correction,
                          rb_plant **out, rb_error *err);
/**
 * C (j w I - A)^-1 B + D of a plant (dense complex LU per frequency: for small models such as
 * rb_plant_reduce's; use rb_freqresp for the full one), entry [k][output][input] at
 * (k * ny + o) * nu + i of re and im (NULL allowed); a frequency on a pole gives re = inf.
 */
rb_status rb_plant_freqresp(const rb_plant *pl, int n, const double *omega, double *re, double *im, rb_error *err);

/* ------------------------------------------------------------------------------------------ */
/* Root loci against one parameter                                                            */
/* ------------------------------------------------------------------------------------------ */

/** Fills p and a for the parameter value (e.g. by rb_model_set_key on a model and
    rb_model_params / rb_model_analysis_options); returns RB_OK or an error with err set. */
typedef rb_status (*rb_locus_setup_fn)(void *user, double value, rb_params *p, rb_analysis_options *a,
                                        rb_error *err);

typedef struct rb_locus rb_locus;

/**
 * The closed-loop eigenvalues (rb_stability_create: lambda of the ideal loop, ln(z)/T of a
 * digital one) of the `modes` (1..64) lowest-frequency non-rigid modes (im >= 0) at each of the n
 * >= 2 strictly increasing values, tracked from value to value by eigenvector continuity (the
 * largest MAC of the displacement part of the closed loop's right eigenvectors; by eigenvalue
 * continuity, nearest to a linear prediction, where the DOF count changes), and every change
 * between "not unstable" and "unstable"
 * (rb_stability_verdict; a singular closed-loop mass matrix counts as unstable) located by
 * bisection on the value to a relative 1e-7. RB_ERR_INVALID when the eigenvalues and verdicts
 * are the same at every value (the parameter does not change the loop).
 */
rb_status rb_locus_create(rb_locus_setup_fn setup, void *user, const double *values, int n, int modes,
                           rb_locus **out, rb_error *err);
void rb_locus_destroy(rb_locus *l);
int rb_locus_point_count(const rb_locus *l);
int rb_locus_mode_count(const rb_locus *l);
/** Branch `mode` at value `point` (NaN when the point has fewer modes), and the point's verdict. */
rb_status rb_locus_get(const rb_locus *l, int point, int mode, double *value, double *re, double *im,
                       rb_verdict *verdict);
int rb_locus_crossing_count(const rb_locus *l);
/** Crossing i: the last value on the stable side, and whether the loop is unstable above it. */
rb_status rb_locus_crossing(const rb_locus *l, int i, double *value, int *unstable_above);
/** Crossing i: the rightmost eigenvalue re + j im [1/s] just past the boundary (ln(z)/T for a
    digital loop: im T is the angle of z on the unit circle) and the tracked branch that crosses
    Re = 0 there (|z| = 1); branch = -1 when none crosses continuously: no tracked branch, or
    |re| > 1e-4 of the tracked eigenvalues' magnitude (an eigenvalue from infinity: a singular
    closed-loop mass matrix at the boundary, e.g. the ideal MEF's g3 bound). */
rb_status rb_locus_crossing_mode(const rb_locus *l, int i, int *branch, double *re, double *im);
/** The MAC (0..1) of branch `mode` at `point` with the same branch at the point before; NaN at
    the first point, where the branch was matched by eigenvalue, and for NULL or out of range. */
double rb_locus_mac(const rb_locus *l, int point, int mode);

/* ------------------------------------------------------------------------------------------ */
/* Frequency response (control design on the plant; see docs/control-design.md)              */
/* ------------------------------------------------------------------------------------------ */

/*
 * The frequency response G(j w) of the plant linearised about the steady spin at a->speed, open
 * loop (no controllers, as rb_plant_create) or closed by the configured ideal PPF/MEF
 * controllers. The hub is free in both. With a digital controller (control.sample_time = T > 0)
 * the closed loop is the discrete one: G(e^{j omega T}) from inputs held from one sampling instant
 * to the next (no actuation delay) to the outputs sampled just before each instant, 0 <= omega
 * <= pi / T (docs/control-design.md, "Digital loop"; a dense method, set-up O(n^3)). Inputs (rb_freqresp_input_name): 0 hub_torque [N m], 1 piezo_moment [N m] at the
 * patch end (added to what the controllers apply). Outputs (rb_freqresp_output_name): 0
 * tip_deflection [m], 1 piezo_sensor theta(l_p) [rad], 2 root_torque S0 R - M0 [N m], 3 hub_angle
 * [rad]. Evaluated on the band structure: one complex band LU with a Schur complement for the hub
 * per frequency, O(n) in the number of elements (no dense matrix).
 *
 * Python (ctypes): create with rb_params/rb_analysis_options from rb_model_params/rb_model_analysis_options,
 * then rb_freqresp_eval with float64 arrays of n (frequencies) and n * 4 * 2 (results).
 */
typedef enum rb_loop {
    RB_LOOP_OPEN = 0,  /**< the plant alone */
    RB_LOOP_CLOSED = 1 /**< with the configured PPF and/or MEF (at least one must be on) */
} rb_loop;
/** "open", "closed"; NULL for other values. */
const char *rb_loop_name(rb_loop l);

typedef struct rb_freqresp rb_freqresp;

/** Linearises p, a (hub free, steady spin at a->speed) for loop; assembles the band matrices once. */
rb_status rb_freqresp_create(const rb_params *p, const rb_analysis_options *a, rb_loop loop, rb_freqresp **out,
                             rb_error *err);
void rb_freqresp_destroy(rb_freqresp *f);
rb_loop rb_freqresp_loop(const rb_freqresp *f);
/** Number of states 2 N of the linearised model (the order of the equivalent x' = A x + B u). */
int rb_freqresp_state_count(const rb_freqresp *f);
/** 2 inputs and 4 outputs, named as above; the index of a name, -1 when unknown. */
int rb_freqresp_input_count(void);
int rb_freqresp_output_count(void);
const char *rb_freqresp_input_name(int i);
const char *rb_freqresp_output_name(int i);
int rb_freqresp_input_index(const char *name);
int rb_freqresp_output_index(const char *name);

/**
 * G(j omega[k]) for n >= 1 frequencies [rad/s], finite, >= 0, strictly increasing. Each output
 * array (NULL allowed) holds n * 4 * 2 values, entry [k][output][input] at (k * 4 + o) * 2 + i:
 * re, im; mag = |G|; phase_deg = arg G in degrees, in [-180, 180) at the first frequency and
 * unwrapped along the list after it (consecutive values of a path differ by less than 180).
 * At omega = 0 with the free hub (singular plant) the exact DC limit is returned: finite for the
 * beam outputs, mag = +inf for a path through the hub's double integrator (re = +-inf, im = 0,
 * phase 0 or -180); a value that limit does not determine is NaN and counted in *undetermined
 * (NULL allowed). RB_ERR_UNSUPPORTED at omega = 0 where the limit is not available (full model at
 * speed). A frequency exactly on an undamped resonance gives mag = +inf, phase NaN. Digital
 * loop: RB_ERR_RANGE above pi / T; a pole on the unit circle to working precision gives mag =
 * +inf, phase NaN, and at omega = 0 (z = 1, the free hub without MEF) RB_ERR_UNSUPPORTED.
 */
rb_status rb_freqresp_eval(const rb_freqresp *f, int n, const double *omega, double *re, double *im, double *mag,
                           double *phase_deg, int *undetermined, rb_error *err);


/* ------------------------------------------------------------------------------------------ */
/* Gain tuning (robust controller design over several speeds; NLopt inside)                   */
/* ------------------------------------------------------------------------------------------ */

/*
 * rb_tune chooses controller gains that maximise the worst damping of the closed loop (ideal, or
 * the sampled-data loop of a digital controller: rb_stability_create) over a list of hub speeds, subject to stability at every speed and to bounds on the gains, with a
 * derivative-free optimiser of NLopt (COBYLA, BOBYQA or Sbplx) started from several points.
 * The shape is NLopt's: create, set, prepare (resolves the default bounds and the start points),
 * run; the gains are optimised in coordinates scaled to [0, 1] between their bounds.
 *
 *   objective RB_TUNE_DAMPING: min over the speeds of the least damping ratio -Re/|lambda| among
 *       the K lowest-frequency non-rigid closed-loop eigenvalues (rb_stability; a conjugate pair
 *       or a real eigenvalue counts as one; K = modes). Not over all eigenvalues: without
 *       structural damping the high finite-element modes sit on the imaginary axis whatever the
 *       gains. RB_TUNE_DECAY: min over the speeds of the smallest -Re(lambda) [1/s] among them.
 *   constraint: at every speed and for every non-rigid eigenvalue (Re - 1e-9 w_ref)/|lambda|
 *       <= 1e-7, the tolerance of the stability verdict (w_ref = 1/rb_params_time_scale); a
 *       singular closed-loop mass matrix counts as violating it. COBYLA takes it as an NLopt
 *       inequality constraint; BOBYQA and Sbplx (bounds only) get a penalty that makes any
 *       infeasible point worse than every feasible one. The answer is re-checked with the
 *       verdict of rb_stability at every speed.
 *
 * Tuning a mef.* gain analyses the loop with MEF on (hub free); tuning ppf.gain with PPF on; the
 * other controller settings come from the options given to rb_tune_create.
 *
 * rb_tune_run_start and rb_tune_evaluate take a const handle and may run at the same time from
 * several threads on one prepared handle; each start is deterministic, so a result does not
 * depend on how the starts were spread over threads. The setters are not thread-safe.
 */

#define RB_TUNE_MAX_GAINS 4

typedef enum rb_tune_gain {
    RB_TUNE_MEF_G1 = 0,  /**< mef.g1 [N m/rad] */
    RB_TUNE_MEF_G2 = 1,  /**< mef.g2 [N m s/rad] */
    RB_TUNE_MEF_G3 = 2,  /**< mef.g3 [-] */
    RB_TUNE_PPF_GAIN = 3 /**< ppf.gain [-] */
} rb_tune_gain;

/** "mef.g1", "mef.g2", "mef.g3", "ppf.gain"; NULL for other values. */
const char *rb_tune_gain_name(rb_tune_gain g);
/** The gain of a name as above; -1 when unknown. */
int rb_tune_gain_from_name(const char *name);

typedef enum rb_tune_objective {
    RB_TUNE_DAMPING = 0, /**< worst damping ratio of the K lowest modes over the speeds */
    RB_TUNE_DECAY = 1    /**< worst decay rate -Re(lambda) [1/s] of the K lowest modes */
} rb_tune_objective;
/** "damping", "decay"; NULL for other values. */
const char *rb_tune_objective_name(rb_tune_objective o);

typedef enum rb_tune_algorithm {
    RB_TUNE_COBYLA = 0, /**< NLOPT_LN_COBYLA, stability as an inequality constraint (default) */
    RB_TUNE_BOBYQA = 1, /**< NLOPT_LN_BOBYQA, stability by a penalty */
    RB_TUNE_SBPLX = 2   /**< NLOPT_LN_SBPLX, stability by a penalty */
} rb_tune_algorithm;
/** "cobyla", "bobyqa", "sbplx"; NULL for other values. */
const char *rb_tune_algorithm_name(rb_tune_algorithm a);

/** Defaults of a new handle. */
#define RB_TUNE_DEFAULT_MODES 3
#define RB_TUNE_DEFAULT_STARTS 8
#define RB_TUNE_DEFAULT_SEED 1ull
#define RB_TUNE_DEFAULT_XTOL_REL 1e-6
#define RB_TUNE_DEFAULT_MAX_EVALS 1000 /**< per start */

typedef struct rb_tune rb_tune;

/**
 * A tuning problem on the system p with the options a (copied; a->speed is replaced by each
 * speed of the list; the gains not tuned keep their values). No gains and no speeds yet;
 * objective damping with K = 3, COBYLA, 8 starts, seed 1, xtol_rel 1e-6, 1000 evaluations per
 * start.
 */
rb_status rb_tune_create(const rb_params *p, const rb_analysis_options *a, rb_tune **out, rb_error *err);
void rb_tune_destroy(rb_tune *t);

/** Adds a gain to tune (each at most once), with default bounds until rb_tune_set_bounds. */
rb_status rb_tune_add_gain(rb_tune *t, rb_tune_gain g, rb_error *err);
/**
 * Bounds of an added gain, lower < upper, both finite (ppf.gain: lower >= 0). NaN for either
 * keeps that side's default. Defaults (resolved by rb_tune_prepare): lower 0; with
 * J = I_h + I_b and w1 the largest first clamped in-plane frequency over the speeds, mef.g1
 * upper 4 J w1^2, mef.g2 upper 4 J w1; mef.g3 upper 0.99 x the smallest over the speeds of the
 * ideal-loop bound (I_h + I_b)/(C_v M^-1 C_v^T) - 1 (the g3 at which the effective hub inertia
 * vanishes, from its Schur complement at g3 = 0 and 1); ppf.gain upper 0.99.
 */
rb_status rb_tune_set_bounds(rb_tune *t, rb_tune_gain g, double lower, double upper, rb_error *err);
/** The speeds [rad/s] (copied; 1..100000 finite values). */
rb_status rb_tune_set_speeds(rb_tune *t, const double *speeds, int n, rb_error *err);
/** Objective and K = modes (1..1000). */
rb_status rb_tune_set_objective(rb_tune *t, rb_tune_objective obj, int modes, rb_error *err);
rb_status rb_tune_set_algorithm(rb_tune *t, rb_tune_algorithm a, rb_error *err);
/**
 * Number of starts (1..10000) and the seed of the start points: start 0 is the gains of the
 * options clipped to the bounds, the others a Latin hypercube in the bounds drawn from the seed.
 */
rb_status rb_tune_set_starts(rb_tune *t, int starts, unsigned long long seed, rb_error *err);
/** Stop a start when the scaled gains move by less than xtol_rel (0 < xtol_rel < 1; also used as
 *  an absolute tolerance on the [0, 1] scale) or after max_evals (>= 1) evaluations. */
rb_status rb_tune_set_stopping(rb_tune *t, double xtol_rel, int max_evals, rb_error *err);

/** Resolves the default bounds and draws the start points. Needs at least one gain and speed.
 *  A setter called afterwards makes the handle unprepared again. */
rb_status rb_tune_prepare(rb_tune *t, rb_error *err);

int rb_tune_gain_count(const rb_tune *t);
/** Gain i (in the order added) and its bounds (resolved after rb_tune_prepare, else NaN for a
 *  default side). */
rb_status rb_tune_get_gain(const rb_tune *t, int i, rb_tune_gain *g, double *lower, double *upper);
int rb_tune_speed_count(const rb_tune *t);
int rb_tune_start_count(const rb_tune *t);
/** The gains of start i (prepared handle). */
rb_status rb_tune_start_point(const rb_tune *t, int i, double *gains);

/** The closed loop at one speed for given gains. */
typedef struct rb_tune_speed_eval {
    double speed;      /**< [rad/s] */
    double damping;    /**< least damping ratio among the K lowest non-rigid eigenvalues */
    double decay;      /**< least -Re(lambda) [1/s] among them */
    double frequency;  /**< |lambda| [rad/s] of the least damped of them */
    int modes;         /**< how many were found (< K when the model has fewer) */
    double max_ratio;  /**< max over all non-rigid eigenvalues of (Re - 1e-9 w_ref)/|lambda|
                            (+inf: singular closed-loop mass matrix) */
    rb_verdict verdict; /**< rb_stability_verdict (unstable for a singular mass matrix) */
} rb_tune_speed_eval;

/** The whole problem for given gains. */
typedef struct rb_tune_eval {
    double objective;   /**< min over the speeds of damping or decay (-inf when singular) */
    double constraint;  /**< max over the speeds of max_ratio - 1e-7: <= 0 is feasible */
    rb_verdict verdict; /**< the worst verdict over the speeds */
} rb_tune_eval;

/**
 * Evaluates gains[rb_tune_gain_count] (in the order added) on a prepared handle exactly as the
 * optimiser does: one rb_stability_create per speed. per_speed (NULL allowed) receives
 * rb_tune_speed_count entries.
 */
rb_status rb_tune_evaluate(const rb_tune *t, const double *gains, rb_tune_eval *ev,
                           rb_tune_speed_eval *per_speed, rb_error *err);
/**
 * How close gains[] sit to a merger of two judged closed-loop eigenvalues (a double root, where
 * the damping changes like the square root of a gain change and the design is fragile): the
 * smallest relative separation over the speeds of two judged eigenvalues (a pair from its
 * conjugate: 2 Im / |lambda|; two real roots: their difference over the larger), and the speed
 * where it occurs (speed may be NULL). +inf when no two are close. RB_TUNE_EDGE_SEPARATION is the
 * separation below which `tune` reports a fragile design.
 */
#define RB_TUNE_EDGE_SEPARATION 0.05
rb_status rb_tune_edge(const rb_tune *t, const double *gains, double *separation, double *speed, rb_error *err);

typedef struct rb_tune_result {
    double gains[RB_TUNE_MAX_GAINS]; /**< the best feasible gains seen (in the order added) */
    double objective;                /**< their objective */
    rb_verdict verdict;              /**< worst verdict over the speeds at those gains */
    int feasible;                    /**< a feasible point was found (verdict not unstable) */
    int start;                       /**< the start it came from */
    int evaluations;                 /**< of this start (rb_tune_run_start) or of all (run) */
    int nlopt_result;                /**< the nlopt_result of nlopt_optimize for that start */
    const char *nlopt_result_name;   /**< its name ("XTOL_REACHED"; static storage) */
} rb_tune_result;

/** Runs start i on a prepared handle (thread-safe on a const handle). A start that finds no
 *  feasible point returns RB_OK with feasible = 0. */
rb_status rb_tune_run_start(const rb_tune *t, int i, rb_tune_result *r, rb_error *err);
/**
 * The best of n start results (highest objective among the feasible, the lowest start index on
 * a tie), re-checked with rb_tune_evaluate; evaluations is the sum. RB_ERR_NOCONV when no start
 * found a point that is not unstable at every speed.
 */
rb_status rb_tune_pick(const rb_tune *t, const rb_tune_result *starts, int n, rb_tune_result *best,
                       rb_error *err);
/** prepare + every start in order + pick, serially; progress (NULL allowed) after each start. */
rb_status rb_tune_run(rb_tune *t, rb_progress_fn progress, void *user, rb_tune_result *best,
                      rb_error *err);

/* ------------------------------------------------------------------------------------------ */
/* Metrics of a simulation run, from its output samples (what `rotbeam sweep` reports)         */
/* ------------------------------------------------------------------------------------------ */

typedef struct rb_run_metrics_options {
    double late_from;       /**< tip_max_late: the samples with t >= late_from [s] */
    double time_tol;        /**< [s] >= 0: a sample within it of a window end counts as inside */
    int window;             /**< tip_max_window over [window_a, window_b], 0 <= A < B */
    double window_a, window_b;
    int settle;             /**< settling time wanted */
    double settle_fraction; /**< F, 0 < F < 1 (default 0.05) */
    double settle_ref;      /**< [m] the threshold is F settle_ref; 0: F times the run's peak |tip| */
} rb_run_metrics_options;

typedef struct rb_run_summary {
    long samples;          /**< output samples seen */
    double tip_max;        /**< max |tip deflection| [m] */
    double tip_max_late;   /**< the same over t >= late_from (0 when no sample there) */
    double peak_torque;    /**< max |hub torque| [N m] */
    double tip_max_window; /**< over the window (NaN: no window, or no sample inside it) */
    long window_samples;   /**< samples inside the window */
    double settling_time;  /**< [s] first output time from which every sample has |tip| <= F ref;
                                INFINITY when the last sample is above; NaN when not wanted.
                                Decided on the samples: its resolution is the output step */
} rb_run_summary;

typedef struct rb_run_metrics rb_run_metrics;

/** Zero everything, settle_fraction 0.05. */
void rb_run_metrics_options_default(rb_run_metrics_options *o);
rb_status rb_run_metrics_create(const rb_run_metrics_options *o, rb_run_metrics **out, rb_error *err);
void rb_run_metrics_destroy(rb_run_metrics *m);
/** An rb_sample_fn (user: the rb_run_metrics); non-zero (stop the run) only when out of memory. */
int rb_run_metrics_sample(void *user, const rb_sample *s);
/** The metrics so far; RB_ERR_NOMEM when a sample could not be recorded. */
rb_status rb_run_metrics_get(const rb_run_metrics *m, rb_run_summary *out, rb_error *err);

/* ------------------------------------------------------------------------------------------ */
/* Random designs of parameter studies (what `rotbeam sweep --sample` draws)                   */
/* ------------------------------------------------------------------------------------------ */

typedef enum rb_dist_kind {
    RB_DIST_UNIFORM = 0, /**< uniform on [a, b), a < b */
    RB_DIST_NORMAL = 1   /**< normal with mean a and standard deviation b > 0 */
} rb_dist_kind;

typedef struct rb_dist {
    rb_dist_kind kind;
    double a, b;
} rb_dist;

typedef enum rb_design {
    RB_DESIGN_LHS = 0, /**< Latin hypercube: the n values one in each of n equally probable strata,
                            the strata in random order */
    RB_DESIGN_MC = 1   /**< independent draws (Monte Carlo) */
} rb_design;

#define RB_SAMPLE_MAX 10000000L /**< the most values one rb_sample_draw gives */

/** Checks the parameters (finite; uniform a < b; normal b > 0); the messages name the rule. */
rb_status rb_dist_check(const rb_dist *d, rb_error *err);
/** The value of the distribution at probability u in (0, 1) (NaN for NULL or u outside). */
double rb_dist_quantile(const rb_dist *d, double u);
/** The standard normal quantile Phi^-1(p), 0 < p < 1 (relative error ~1e-15); NaN outside. */
double rb_normal_quantile(double p);
/**
 * n values (1..RB_SAMPLE_MAX) of d into out[n], by the design, from the generator of stream
 * (>= 0) of seed: streams are independent, so the values of one varied key do not depend on
 * the others; the same seed, stream and n give the same values on every machine. Details of
 * the generator (xoshiro256** seeded by splitmix64) in src/model/sampling.c.
 */
rb_status rb_sample_draw(rb_design design, unsigned long long seed, int stream, const rb_dist *d, long n,
                         double *out, rb_error *err);
/* ------------------------------------------------------------------------------------------ */
/* The paper's study (Section 4.2): PPF against PPF + MEF at several hub speeds               */
/* (src/study/; what `rotbeam paper` runs, for the Table 1 system or a user's beam)           */
/* ------------------------------------------------------------------------------------------ */

/**
 * Oscillation about the drift of a signal v(t) over the window t0 <= t <= t1 (the samples with
 * finite t and v inside it): the least-squares straight line a + b t through those samples is
 * the drift (slow, quasi-static motion); *mean receives the mean of v, *amplitude half the
 * peak-to-peak of v - (a + b t). A steady offset or a linear drift gives amplitude 0; A sin(w t)
 * over many periods gives about A. NaN in both when fewer than 2 samples (or one distinct time)
 * are inside. mean or amplitude may be NULL.
 */
rb_status rb_oscillation_about_drift(const double *t, const double *v, long n, double t0, double t1,
                                     double *mean, double *amplitude, rb_error *err);

#define RB_PAPER_MAX_SPEEDS 8 /**< hub speeds of one study */
#define RB_PAPER_MAX_MODES 10 /**< modes of the frequency table */

/** The cases at each speed. */
typedef enum rb_paper_kind {
    RB_PAPER_CASE_1 = 0, /**< PPF only, hub at the prescribed constant speed */
    RB_PAPER_CASE_2,     /**< PPF + MEF with the speed's gains, hub free about the constant reference */
    RB_PAPER_CASE_2B,    /**< only where case 2 is unstable: g3 = g3_margin x the largest stable g3 */
    RB_PAPER_CASE_TUNED, /**< case 2 with the MEF gains rb_tune finds at that speed */
    RB_PAPER_KINDS
} rb_paper_kind;

/** "1", "2", "2b", "tuned" (NULL outside). */
const char *rb_paper_kind_name(rb_paper_kind k);

typedef struct rb_paper_speed {
    double speed;      /**< [rad/s], >= 0 */
    double g1, g2, g3; /**< the MEF gains of case 2 at this speed (Eq. 51) */
    int figure;        /**< the paper's figure number (0: none) */
} rb_paper_speed;

typedef struct rb_paper_options {
    int nspeeds; /**< 1 .. RB_PAPER_MAX_SPEEDS */
    rb_paper_speed speeds[RB_PAPER_MAX_SPEEDS];
    rb_dyn_model model;         /**< of the runs and analyses (the paper's: simplified) */
    rb_control_options control; /**< the PPF of every case (ppf_enabled is forced on) and
                                     sample_time/delay; the MEF gains come from speeds[] */
    double tip_deflection;      /**< [m] initial static tip pluck */
    double duration, step, rtol, atol; /**< every run */
    rb_solver_method method;
    long max_steps;
    double window_start;        /**< [s] the metrics of a run are over window_start .. duration */
    double g3_margin;           /**< case 2b, 0 < margin <= 1 */
    int tune;                   /**< 1: the tuned case (rb_tune of g1, g2, g3 at each speed alone) */
    int tune_modes, tune_starts, tune_max_evals;
    unsigned long long tune_seed;
    int freq_elements;          /**< mesh of the frequency table (the runs use rb_params.elements) */
    int freq_modes;             /**< 1 .. RB_PAPER_MAX_MODES */
} rb_paper_options;

/**
 * The paper's study: speeds 0.3, 1, 3, 4.5 rad/s with the gains of Figs. 3-6 ((90, 30, 30),
 * (80, 25, 30), (70, 25, 25), (15, 15, 10)), simplified model, PPF of rb_control_options_default
 * for the beam length (xi_f 0.02, omega_f 4.30 rad/s, gain 1, patch L/10), 10 mm pluck, 40 s,
 * output every 0.01 s, rtol 1e-6, atol 1e-8, Radau, window 30 s, margin 0.99, tuned case with
 * RB_TUNE_DEFAULT_MODES modes, 4 starts, 300 evaluations, seed 1; 40 elements and 5 modes for the
 * frequency table.
 */
void rb_paper_options_default(rb_paper_options *o, double beam_length);

typedef struct rb_paper rb_paper;

/** A study of the system p (its mesh is the runs'); checks the options. */
rb_status rb_paper_create(const rb_params *p, const rb_paper_options *o, rb_paper **out, rb_error *err);
void rb_paper_destroy(rb_paper *s);

/* The named steps, in order (rb_paper_run does them all). The per-speed and per-case steps touch
 * only their speed or case: different ones may run in parallel threads. */

/** Step 1: natural frequencies (clamped and free hub) at rest and at each speed. */
rb_status rb_paper_frequencies(rb_paper *s, rb_error *err);
/** Step 2: closed-loop stability of cases 1 and 2 at speed is; where case 2 is unstable, the
 *  largest stable g3 and case 2b. */
rb_status rb_paper_analyse_speed(rb_paper *s, int is, rb_error *err);
/** Step 3 (options.tune): rb_tune of the MEF gains at speed is (after step 2), the paper's gains
 *  evaluated the same way, and the tuned case's stability. No stable gains is a finding (RB_OK).
 *  Cancelled by the check of rb_paper_set_cancel: RB_ERR_CANCELLED, the speed not tuned. */
rb_status rb_paper_tune_speed(rb_paper *s, int is, rb_error *err);
/**
 * A cancel check for the steps that take no progress argument: rb_paper_tune_speed calls
 * check(user, fraction) after each start of its rb_tune (fraction: the share of the starts
 * done), and a non-zero return cancels that speed's tuning (RB_ERR_CANCELLED). The check may be
 * called from several threads at once (the per-speed steps in parallel threads). check NULL:
 * none (the default). rb_paper_simulate_case takes its own progress argument.
 */
rb_status rb_paper_set_cancel(rb_paper *s, rb_progress_fn check, void *user);
/**
 * Step 4: the run of one case (after steps 2 and 3; a case that is not used returns RB_OK and
 * does nothing). A run that stops (integrator, or |tip| beyond the beam length) is a finding:
 * diverged when its loop is unstable, stopped otherwise; RB_OK either way. A non-zero return of
 * progress cancels: RB_ERR_CANCELLED, the case marked cancelled (rb_paper_case.cancelled) with
 * the rows computed up to there kept (rb_paper_tip).
 */
rb_status rb_paper_simulate_case(rb_paper *s, int is, rb_paper_kind k, rb_progress_fn progress, void *user,
                                 rb_error *err);
/** Every step in order, serially; progress gets the fraction of the runs. */
rb_status rb_paper_run(rb_paper *s, rb_progress_fn progress, void *user, rb_error *err);

/** What the study holds for one case. */
typedef struct rb_paper_case {
    int used;                    /**< the case exists at this speed */
    rb_paper_kind kind;
    double speed;                /**< [rad/s] */
    rb_sim_options options;      /**< exactly what was analysed and run */
    rb_verdict verdict;          /**< closed-loop stability (rb_stability_create) */
    double zeta, zeta_frequency; /**< least damped non-rigid eigenvalue: ratio, |lambda| [rad/s] */
    double zeta_lowest, zeta_lowest_frequency; /**< the same over the tune_modes lowest */
    double inertia;              /**< effective hub inertia [kg m^2] (NaN without a free hub) */
    int simulated;               /**< step 4 ran for it */
    rb_status status;            /**< of rb_sim_run */
    int diverged;                /**< stopped early and the loop is unstable */
    int stopped;                 /**< stopped early although the loop is not unstable */
    int cancelled;               /**< the progress callback cancelled the run (RB_ERR_CANCELLED):
                                      neither diverged nor stopped; its rows up to t_stop kept */
    int over_limit;              /**< the stop was |tip| beyond the beam length */
    double t_stop;               /**< [s] where it stopped; cancelled: the last output time
                                      kept (NaN: complete, or never run) */
    long rows;                   /**< output samples (t = k step, k < rows) */
    double max_tip;              /**< [m] largest |tip| over the window (NaN unless complete) */
    double tip_mean;             /**< [m] mean tip over the window (NaN unless complete) */
    double tip_amplitude;        /**< [m] rb_oscillation_about_drift over the window */
    double wall;                 /**< [s] of the run */
    rb_sim_stats stats;
    char message[RB_ERROR_MESSAGE_SIZE]; /**< the run's error message ("" when none) */
} rb_paper_case;

rb_status rb_paper_get_case(const rb_paper *s, int is, rb_paper_kind k, rb_paper_case *out);
/** The tip deflection [m] of a run at t = r step, r < *rows (NaN where there is none); NULL
 *  when not simulated. Owned by the study. */
const double *rb_paper_tip(const rb_paper *s, int is, rb_paper_kind k, long *rows);

/** What the study found at one speed besides the cases. */
typedef struct rb_paper_speed_result {
    double g3_largest;           /**< the largest stable g3 (NaN: case 2 not unstable, or
                                      unstable already at g3 = 0) */
    int g3_unstable_at_zero;     /**< case 2 is unstable with g3 = 0 too (no case 2b) */
    int tune_found;              /**< rb_tune found stable gains (the tuned case exists) */
    double tuned[3];             /**< their g1, g2, g3 */
    double tune_upper[3];        /**< the default upper bounds of g1, g2, g3 */
    rb_tune_speed_eval tuned_eval, paper_eval; /**< the tuned and the speed's gains */
} rb_paper_speed_result;

rb_status rb_paper_get_speed(const rb_paper *s, int is, rb_paper_speed_result *out);
/** A natural frequency [rad/s] of the table: ifs 0 at rest, 1 + is at speed is; sim_mesh 0: the
 *  freq_elements mesh, 1: the runs' mesh. */
rb_status rb_paper_get_frequency(const rb_paper *s, rb_hub_bc hub, int ifs, int mode, int sim_mesh,
                                 double *omega);
#if defined(__GNUC__)
#pragma GCC visibility pop
#endif

#ifdef __cplusplus
}
#endif

#endif /* ROTBEAM_H */
