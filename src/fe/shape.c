/* Shape functions of Eq. 19 (erratum: last Hermite function is -s^2/l + s^3/l^2). */
#include "fe/shape.h"

void rb_shape_axial(double s, double l, double n[2], double dn[2])
{
    const double xi = s / l;
    n[0] = 1.0 - xi;
    n[1] = xi;
    if (dn) {
        dn[0] = -1.0 / l;
        dn[1] = 1.0 / l;
    }
}

void rb_shape_hermite(double s, double l, double n[4], double d1[4], double d2[4])
{
    const double l2 = l * l, l3 = l2 * l;
    const double s2 = s * s, s3 = s2 * s;
    n[0] = 1.0 - 3.0 * s2 / l2 + 2.0 * s3 / l3;
    n[1] = s - 2.0 * s2 / l + s3 / l2;
    n[2] = 3.0 * s2 / l2 - 2.0 * s3 / l3;
    n[3] = -s2 / l + s3 / l2;
    if (d1) {
        d1[0] = -6.0 * s / l2 + 6.0 * s2 / l3;
        d1[1] = 1.0 - 4.0 * s / l + 3.0 * s2 / l2;
        d1[2] = 6.0 * s / l2 - 6.0 * s2 / l3;
        d1[3] = -2.0 * s / l + 3.0 * s2 / l2;
    }
    if (d2) {
        d2[0] = -6.0 / l2 + 12.0 * s / l3;
        d2[1] = -4.0 / l + 6.0 * s / l2;
        d2[2] = 6.0 / l2 - 12.0 * s / l3;
        d2[3] = -2.0 / l + 6.0 * s / l2;
    }
}

void rb_gauss_rule(double l, double s[RB_GAUSS_POINTS], double w[RB_GAUSS_POINTS])
{
    /* 5-point Gauss-Legendre on [-1, 1], exact for polynomials up to degree 9. */
    static const double xg[RB_GAUSS_POINTS] = {-0.9061798459386640, -0.5384693101056831, 0.0,
                                               0.5384693101056831, 0.9061798459386640};
    static const double wg[RB_GAUSS_POINTS] = {0.2369268850561891, 0.4786286704993665,
                                               0.5688888888888889, 0.4786286704993665,
                                               0.2369268850561891};
    for (int i = 0; i < RB_GAUSS_POINTS; i++) {
        s[i] = 0.5 * l * (xg[i] + 1.0);
        w[i] = 0.5 * l * wg[i];
    }
}
