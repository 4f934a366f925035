/*
 * Centrifugal (geometric) stiffness k_v2, Eq. 31 with the erratum N_v'^T N_v':
 *   k_v2 = integral_0^l rhoA [R (L - x) + (L^2 - x^2)/2] N_v'^T N_v' ds,   x = x0 + s.
 * Multiplied by the squared hub speed it is the stiffening of Eq. 45/47. The integrand is a
 * polynomial of degree 6 in s, integrated exactly by the 5-point Gauss rule.
 */
#include "fe/element.h"
#include <stddef.h>

#include "fe/shape.h"

void rb_elem_geometric_stiffness(double rhoA, double R, double L, double x0, double l, double k[16])
{
    double s[RB_GAUSS_POINTS], w[RB_GAUSS_POINTS];
    rb_gauss_rule(l, s, w);
    for (int i = 0; i < 16; i++) k[i] = 0.0;
    for (int g = 0; g < RB_GAUSS_POINTS; g++) {
        const double x = x0 + s[g];
        const double force = rhoA * (R * (L - x) + 0.5 * (L * L - x * x)); /* F / speed^2, Eq. 5 */
        double n[4], d1[4];
        rb_shape_hermite(s[g], l, n, d1, NULL);
        for (int a = 0; a < 4; a++)
            for (int b = 0; b < 4; b++) k[4 * a + b] += w[g] * force * d1[a] * d1[b];
    }
}
