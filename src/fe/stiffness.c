/* Elastic stiffness matrices, Eqs. 26-27 (closed forms). */
#include "fe/element.h"

void rb_elem_stiffness_axial(double EA, double l, double k[4])
{
    const double c = EA / l;
    k[0] = c;
    k[1] = -c;
    k[2] = -c;
    k[3] = c;
}

void rb_elem_stiffness_transverse(double EI, double l, double k[16])
{
    const double c = EI / (l * l * l);
    const double t[16] = {12.0,     6.0 * l,       -12.0,    6.0 * l,
                          6.0 * l,  4.0 * l * l,   -6.0 * l, 2.0 * l * l,
                          -12.0,    -6.0 * l,      12.0,     -6.0 * l,
                          6.0 * l,  2.0 * l * l,   -6.0 * l, 4.0 * l * l};
    for (int i = 0; i < 16; i++) k[i] = c * t[i];
}
