/* Internal interfaces of the modal solvers (src/modal/). */
#ifndef RB_MODAL_INTERNAL_H
#define RB_MODAL_INTERNAL_H

#include <complex.h>

#include "fe/assembly.h"
#include "linalg/band.h"
#include "rotbeam.h"

/** Warm-start storage for the subspace iteration (n x p trial vectors), owned by a plan. */
typedef struct rb_subspace {
    int n, p;
    double *X;
} rb_subspace;
void rb_subspace_free(rb_subspace *w);

/**
 * Lowest `count` eigenpairs of K phi = lambda M phi for symmetric band K, M (M positive
 * definite), see band_eigen.c. vecs (count x n, column k at vecs + k*n, M-normalised) and
 * warm (reused trial vectors) may be NULL.
 */
rb_status rb_band_eigen_lowest(const rb_band *K, const rb_band *M, int count, double *lambda,
                               double *vecs, rb_subspace *warm, rb_error *err);

/** Internal signal, never returned by a public function: K is not positive definite, the caller
    falls back to the band reduction (not an error, and not one of the public rb_status codes). */
#define RB_EIGEN_INDEFINITE ((rb_status)1)

/** Largest order of the dense eigensolver (two n x n matrices: 64 MB at 2000). */
#define RB_DENSE_EIGEN_MAX_ORDER 2000

/**
 * Lowest `count` eigenpairs of K phi = lambda M phi by dense LAPACK (dense_eigen.c), for
 * requests too large for subspace iteration. RB_EIGEN_INDEFINITE without a message when K is
 * not positive definite. vecs as for rb_band_eigen_lowest (may be NULL).
 */
rb_status rb_dense_eigen_lowest(const rb_band *K, const rb_band *M, int count, double *lambda,
                                double *vecs, rb_error *err);

/**
 * Largest count rb_band_eigen_lowest serves for order n: n up to RB_DENSE_EIGEN_MAX_ORDER,
 * else n/4 - 1 (subspace iteration needs p = max(2 count, count + 8) <= n/2 trial vectors).
 */
int rb_band_eigen_max_count(int n);

/** Transverse stiffness at speed W: Kv + W^2 (Kv2 - Mv) in-plane, Kv + W^2 Kv2 flapwise. */
void rb_modal_speed_stiffness(const rb_fe *fe, rb_plane plane, double speed, rb_band *out);

/**
 * Free hub, simplified model: (K_W, Mv - c c^T / J) with c = Cv^T, J = I_h + I_b, by the secular
 * equation 1 + (mu/J) c^T (K_W - mu Mv)^{-1} c = 0 bracketed by the clamped eigenvalues.
 * shapes (count x (nv+1), [v; alpha]) may be NULL.
 */
rb_status rb_modal_free_hub(const rb_fe *fe, const rb_band *Kw, int count, double *omega,
                            double complex *shapes, rb_subspace *warm, rb_error *err);

/**
 * Full model (axial + transverse, Coriolis coupling), clamped or free hub: dense gyroscopic
 * eigenproblem M q'' + G q' + K q = 0 solved through the Hermitian matrix i L^T S^{-1} L.
 * shapes (count x size) and axial (count) may be NULL.
 */
rb_status rb_modal_gyroscopic(const rb_fe *fe, rb_hub_bc hub, rb_plane plane, double speed,
                              int count, double *omega, double *axial, double complex *shapes,
                              rb_error *err);

/** The plan's finite-element model and options. */
const rb_fe *rb_modal_fe(const rb_modal *m);
const rb_modal_options *rb_modal_get_options(const rb_modal *m);

/** Largest number of modes the plan can return. */
int rb_modal_max_modes(const rb_modal *m);
/** Solves for `count` modes with complex shapes (rb_modal_shape_size entries each). */
rb_status rb_modal_solve_complex(rb_modal *m, double speed, int count, double *omega,
                                 double *axial, double complex *shapes, rb_error *err);
/** out = W a, W = blockdiag(Mu, Mv, J): the metric in which shapes are compared (MAC). */
void rb_modal_metric_apply(const rb_modal *m, const double complex *a, double complex *out);
/** a^H b over the shape entries. */
double complex rb_modal_dot(const rb_modal *m, const double complex *a, const double complex *b);

/**
 * Scales the complex shape phi (rb_modal_shape_size entries) to unit tip deflection, v(L) = 1,
 * or, when |v(L)| < RB_SHAPE_TIP_FLOOR x the largest nodal |v|, to a largest nodal deflection of
 * +1. Returns the kind used (RB_SHAPE_TIP or RB_SHAPE_MAX), and the tip value before scaling.
 */
#define RB_SHAPE_TIP_FLOOR 1e-6
rb_shape_scale rb_shape_normalise(const rb_fe *fe, const rb_modal_options *o, double complex *phi,
                                  double complex *tip_before);
/** Offset of the transverse block [v_1, theta_1, ..., v_n, theta_n] in a shape of the plan. */
int rb_shape_v_offset(const rb_modal_options *o, const rb_fe *fe);
/**
 * Real deflection and slope at x in [0, L] of the transverse block v2n (2n reals, clamped root)
 * through the cubic Hermite interpolant of the element that holds x.
 */
void rb_shape_eval(const rb_fe *fe, const double *v2n, double x, double *v, double *theta);
/**
 * MAC |a^H W b|^2 / (a^H W a)(b^H W b) of two shapes of the plan (W: rb_modal_metric_apply);
 * work has room for 2 shapes.
 */
double rb_modal_mac(const rb_modal *m, const double complex *a, const double complex *b,
                    double complex *work);

/**
 * Rayleigh-Ritz refinement (rayleigh_refine.c) of the simplified/linear transverse problem of the
 * plan's plane at hub speed `speed` on the span of the nvec vectors V (fe->nv entries each, column
 * j at V + j nv), with V^T K V and V^T Mv V evaluated element by element (fe/energy.h): the lowest
 * count eigenvalues into lambda, their Mv-normalised vectors into vecs (count x nv; not V), and
 * bound[k] (NULL: not wanted) a bound on the relative round-off of lambda[k]'s evaluation,
 * *theta_max (NULL allowed) the largest Ritz value of the subspace.
 */
rb_status rb_modal_ritz_refine(const rb_params *p, const rb_fe *fe, const rb_modal_options *o, double speed,
                               const double *V, int nvec, int count, double *lambda, double *vecs,
                               double *bound, double *theta_max, rb_error *err);

/** A Campbell diagram: points, the problem it came from, and (optionally) the mode shapes. */
struct rb_campbell {
    int nspeeds, count;
    rb_mode_point *pt;       /* nspeeds x count */
    rb_params p;             /* the problem, for crossings and shapes */
    rb_modal_options o;
    int size;                /* shape size (0: shapes not kept) */
    int nodes;               /* mesh nodes n + 1 */
    double *x;               /* node positions (nodes) */
    double complex *shapes;  /* nspeeds x count x size, normalised; NULL: not kept */
    rb_shape_scale *scale;   /* nspeeds x count */
};

/** Allocates the shape storage of c (x, shapes, scale) for the plan m; see mode_shape.c. */
rb_status rb_campbell_alloc_shapes(rb_campbell *c, const rb_modal *m, rb_error *err);
/** Stores the first c->count shapes of speed is (sh: the plan's shapes at that speed), scaled. */
void rb_campbell_store_shapes(rb_campbell *c, const rb_modal *m, int is, const double complex *sh);

#endif
