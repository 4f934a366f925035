/*
 * The output time as it is reported: k * step without the binary noise of the product (see
 * rotbeam.h). Rounding t to 15 significant digits is what printf's %.15g and strtod do; this
 * computes the same number without them (~10x cheaper: it runs for every output row):
 *   m = the integer nearest to |t| 10^k, k chosen so that 1e14 <= |t| 10^k < 1e15 (the 15
 *       digits); the product is exact as p + e, with e = fma(|t|, 10^k, -p);
 *   r = m / 10^k: one correctly rounded IEEE division of exact operands (m < 2^53, 10^k exact
 *       for k <= 22), which is the double nearest to the decimal m 10^-k, what strtod returns.
 * A product within 1e-6 of a rounding tie (printf rounds exact ties to even) and |t| outside
 * [1e-8, 1e15) (10^k not exact, or a division instead of a product) take printf and strtod.
 * tests/test_output_time.c compares the two on millions of times.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "rotbeam.h"

/* 10^k, k = 0..22: every one exact in a double */
static const double pow10_exact[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                       1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

static double round15_printf(double t)
{
    char buf[40];
    snprintf(buf, sizeof buf, "%.15g", t);
    return strtod(buf, NULL);
}

/* |t| rounded to 15 significant digits (0 < |t|: the caller checked it is finite, non-zero) */
static double round15(double t)
{
    const double at = fabs(t);
    if (!(at >= 1e-8 && at < 1e15))
        return round15_printf(t);
    int k = 14 - (int)floor(log10(at));
    if (k < 0 || k > 22)
        return round15_printf(t);
    double p = at * pow10_exact[k];
    if (p < 1e14 && k < 22) /* log10 was one off */
        p = at * pow10_exact[++k];
    else if (p >= 1e15 && k > 0)
        p = at * pow10_exact[--k];
    const double s = pow10_exact[k], e = fma(at, s, -p); /* at s = p + e exactly */
    const double m0 = floor(p), frac = (p - m0) + e;     /* p - m0 exact: 0 <= p - m0 < 1 */
    if (fabs(frac - 0.5) < 1e-6 || !(p >= 1e14 && p < 1e15))
        return round15_printf(t);
    const double r = (m0 + (frac > 0.5 ? 1.0 : 0.0)) / s;
    return t < 0 ? -r : r;
}

double rb_sim_output_time(double t, double step)
{
    if (!isfinite(t) || t == 0)
        return t;
    const double r = round15(t);
    return fabs(r - t) <= 1e-9 * fabs(step) ? r : t;
}
