/*
 * Shape functions (Eq. 19, with the erratum on the last Hermite function) and the Gauss rule
 * used to integrate the element matrices exactly.
 *
 * s is the local coordinate in [0, l] (the paper's x-bar).
 */
#ifndef RB_FE_SHAPE_H
#define RB_FE_SHAPE_H

/** Linear axial shape functions N_u = [1 - s/l, s/l] and their s-derivatives. */
void rb_shape_axial(double s, double l, double n[2], double dn[2]);

/**
 * Cubic Hermite transverse shape functions N_v for DOFs [v1, theta1, v2, theta2]:
 *   1 - 3s^2/l^2 + 2s^3/l^3,  s - 2s^2/l + s^3/l^2,  3s^2/l^2 - 2s^3/l^3,  -s^2/l + s^3/l^2
 * with first and second derivatives (d1, d2 may be NULL).
 */
void rb_shape_hermite(double s, double l, double n[4], double d1[4], double d2[4]);

/** Gauss-Legendre rule on [0, l] with RB_GAUSS_POINTS points (exact to degree 2*points-1). */
#define RB_GAUSS_POINTS 5
void rb_gauss_rule(double l, double s[RB_GAUSS_POINTS], double w[RB_GAUSS_POINTS]);

#endif
