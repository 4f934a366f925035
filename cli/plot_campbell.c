/*
 * Campbell diagrams with PLplot (see plot_campbell.h). The PLplot pitfalls (a prompt for a
 * missing driver, the black default background, its messages on stdout/stderr, its exit() on a
 * fatal error) are handled by plot_common.c, which sets up the page.
 */
#include <math.h>
#include <plplot.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "plot_campbell.h"
#include "plot_common.h"

#define CHAR_SCALE 0.9 /* of PLplot's default character height */
/* The plot's viewport on the page (normalised); the legend goes in the right margin. */
#define VP_X0 0.085
#define VP_X1 0.77
#define VP_Y0 0.09
#define VP_Y1 0.92
#define LEGEND_GAP 0.02 /* viewport widths between the plot and the legend */

/* Markers on every point only up to this many speeds (beyond, they hide the lines), smaller
 * above the first number. */
#define SMALL_MARKERS_ABOVE_SPEEDS 60
#define MARKERS_UP_TO_SPEEDS 150
#define MARKER_SIZE 0.55 /* of the character height */
/* Legend entries "branch k" at most; more branches get one summary entry. */
#define LEGEND_BRANCHES 12

#define MARKER "\xe2\x97\x8f"    /* U+25CF black circle */
#define AMBIGUOUS "\xe2\x97\x87" /* U+25C7 white diamond */
#define CROSSING "\xe2\x97\x8b"  /* U+25CB white circle */

/* Colour map 0: fixed entries, then the branch palette (colour-blind friendly, Okabe & Ito
 * plus a few, without grey: grey is for the reference lines). */
enum { COL_BACKGROUND, COL_AXES, COL_REFERENCE, COL_GRID, COL_AMBIGUOUS, COL_FIRST_BRANCH };
static const int palette[][3] = {
    {255, 255, 255}, /* background */
    {0, 0, 0},       /* axes, text */
    {110, 110, 110}, /* omega = k Omega */
    {228, 228, 228}, /* grid */
    {0, 0, 0},       /* ambiguous markers */
    {0, 114, 178},   /* branches: blue */
    {213, 94, 0},    /* vermillion */
    {0, 158, 115},   /* bluish green */
    {204, 121, 167}, /* reddish purple */
    {230, 159, 0},   /* orange */
    {86, 180, 233},  /* sky blue */
    {120, 60, 20},   /* brown */
    {150, 40, 200},  /* violet */
    {180, 180, 0},   /* olive */
};
#define N_COLOURS ((int)(sizeof palette / sizeof palette[0]))
#define N_BRANCH_COLOURS (N_COLOURS - COL_FIRST_BRANCH)

static int branch_colour(int branch)
{
    return COL_FIRST_BRANCH + (branch > 0 ? branch - 1 : 0) % N_BRANCH_COLOURS;
}

/* ---- the diagram ------------------------------------------------------------------------ */

typedef struct point {
    int branch, ispeed, ambiguous;
    double speed, omega;
} point;

static int by_branch_then_speed(const void *pa, const void *pb)
{
    const point *a = pa, *b = pb;
    if (a->branch != b->branch)
        return a->branch < b->branch ? -1 : 1;
    return (a->ispeed > b->ispeed) - (a->ispeed < b->ispeed);
}

#define MAX_HARMONIC_LINES 16

typedef struct diagram {
    point *pts;
    size_t npts;
    int nspeeds, nbranches, any_ambiguous;
    double xmin, xmax, ymin, ymax; /* the window, in plotted units (log10 of them on a log axis) */
    int xexp, yexp;          /* plotted units: 10^xexp and 10^yexp of the unit */
    const char *title;
    const char *unit;        /* "rad/s", "Hz", "rpm" */
    int log_y;               /* frequency axis logarithmic */
    int nh;                  /* harmonic lines omega = k Omega */
    int harmonic[MAX_HARMONIC_LINES];
    char label[MAX_HARMONIC_LINES][32];
    PLFLT *cx, *cy;          /* crossings (plotted units) */
    int ncross;
} diagram;

/* The slope of omega = k Omega in plotted units (linear axes). */
static double slope(const diagram *d, int k) { return k * pow(10.0, d->xexp - d->yexp); }
static int line_style(int r) { return 2 + r % 7; }

/* 0 below 10^4, else the power of 1000 that brings the axis maximum below 10^4 (PLplot would
 * otherwise put an "(x10^n)" factor at the end of the axis, where it can fall off the page). */
static int axis_exponent(double max)
{
    int e = 0;
    while (max >= 1e4 && e < 300) {
        max /= 1e3;
        e += 3;
    }
    return e;
}

/* The lines omega = k Omega: different dashes, labelled at their ends (a log axis: sampled). */
static void draw_reference_lines(const diagram *d)
{
    enum { N = 200 };
    plcol0(COL_REFERENCE);
    plwidth(1.5);
    for (int r = 0; r < d->nh; r++) {
        double m = slope(d, d->harmonic[r]);
        PLFLT x[N], y[N];
        int n = 0;
        pllsty(line_style(r));
        if (!d->log_y) {
            x[0] = d->xmin, x[1] = d->xmax, y[0] = m * d->xmin, y[1] = m * d->xmax;
            n = 2;
        } else
            for (int i = 0; i < N; i++) {
                const double xs = d->xmin + (d->xmax - d->xmin) * i / (N - 1.0);
                if (m * xs <= 0.0) continue;
                x[n] = xs;
                y[n++] = log10(m * xs);
            }
        if (n >= 2) plline(n, x, y);
    }
    pllsty(1);
}

/*
 * Labels of the reference lines. A line that leaves the window through the right edge below the
 * legend (whose lower edge is `legend_bottom`, in viewport units) gets its label just outside
 * that edge, labels pushed apart when the lines end close together; any other line gets its
 * label along the line, just inside the window.
 */
static void label_reference_lines(const diagram *d, double legend_bottom)
{
    PLFLT px0, px1, py0, py1, vx0, vx1, vy0, vy1, def_ht, ht;
    double mm_w, mm_h, gap, pos[MAX_HARMONIC_LINES];
    int at_right[MAX_HARMONIC_LINES];

    if (d->log_y)
        return; /* on a log axis the legend names the lines */

    plgspa(&px0, &px1, &py0, &py1);
    plgvpd(&vx0, &vx1, &vy0, &vy1);
    plschr(0, 0.85 * CHAR_SCALE);
    plgchr(&def_ht, &ht);
    mm_w = (px1 - px0) * (vx1 - vx0); /* viewport size in mm */
    mm_h = (py1 - py0) * (vy1 - vy0);
    gap = 1.25 * ht / mm_h; /* label spacing in viewport units */

    for (int r = 0; r < d->nh; r++) {
        pos[r] = (slope(d, d->harmonic[r]) * d->xmax - d->ymin) / (d->ymax - d->ymin);
        at_right[r] = pos[r] >= 0.0 && pos[r] <= 1.0 && pos[r] < legend_bottom - gap;
    }
    /* Push right-edge labels apart (they are in increasing order of k, so of pos). */
    for (int r = 1; r < d->nh; r++) {
        if (at_right[r] && at_right[r - 1] && pos[r] - pos[r - 1] < gap) {
            double mid = 0.5 * (pos[r] + pos[r - 1]);
            pos[r - 1] = fmax(0.0, mid - 0.5 * gap);
            pos[r] = pos[r - 1] + gap;
        }
    }

    plcol0(COL_REFERENCE);
    for (int r = 0; r < d->nh; r++) {
        double m = slope(d, d->harmonic[r]), x_end, x_start, sx, sy, ux, uy, len, xl, yl;
        if (at_right[r]) {
            plmtex("rv", 0.5, pos[r], 0.0, d->label[r]);
            continue;
        }
        /* Along the line, near where it leaves the window (through the top, or through the
         * right edge next to the legend), clear of it on its upper left (the text is centred
         * vertically on its reference point). */
        x_end = fmin(d->xmax, d->ymax / m);
        x_start = fmax(d->xmin, d->ymin / m);
        if (x_end <= x_start + 0.05 * (d->xmax - d->xmin))
            continue; /* (almost) nothing of the line is visible */
        sx = mm_w / (d->xmax - d->xmin);
        sy = mm_h / (d->ymax - d->ymin);
        ux = sx;
        uy = m * sy;
        len = hypot(ux, uy);
        xl = x_start + 0.97 * (x_end - x_start);
        yl = m * xl;
        xl += -uy / len * (1.1 * ht + 0.8) / sx;
        yl += ux / len * (1.1 * ht + 0.8) / sy;
        plptex(xl, yl, 1.0, m, 1.0, d->label[r]);
    }
    plschr(0, CHAR_SCALE);
}

/* Draws n points of one branch at consecutive speeds: a line, and markers of the given size
 * (0: none, except for a lone point, which would be invisible otherwise). */
static void draw_run(const point *first, size_t n, double marker_size, PLFLT *x, PLFLT *y)
{
    for (size_t k = 0; k < n; k++) {
        x[k] = first[k].speed;
        y[k] = first[k].omega;
    }
    plcol0(branch_colour(first->branch));
    plwidth(2.0);
    if (n >= 2)
        plline((PLINT)n, x, y);
    if (marker_size > 0 || n == 1) {
        plschr(0, (marker_size > 0 ? marker_size : MARKER_SIZE) * CHAR_SCALE);
        plstring((PLINT)n, x, y, MARKER);
        plschr(0, CHAR_SCALE);
    }
}

static void draw_ambiguous(const diagram *d, PLFLT *x, PLFLT *y)
{
    PLINT n = 0;
    for (size_t k = 0; k < d->npts; k++) {
        if (d->pts[k].ambiguous) {
            x[n] = d->pts[k].speed;
            y[n] = d->pts[k].omega;
            n++;
        }
    }
    if (n) {
        plcol0(COL_AMBIGUOUS);
        plschr(0, CHAR_SCALE);
        plstring(n, x, y, AMBIGUOUS);
    }
}

/* The legend in the right margin, top-aligned with the plot; returns its lower edge in
 * viewport units (1 = top of the plot). */
static double draw_legend(const diagram *d, int markers)
{
    enum { MAX_ENTRIES = LEGEND_BRANCHES + MAX_HARMONIC_LINES + 4 };
    char texts[MAX_ENTRIES][64];
    const char *text[MAX_ENTRIES], *symbols[MAX_ENTRIES];
    PLINT opt[MAX_ENTRIES], text_colours[MAX_ENTRIES], line_colours[MAX_ENTRIES];
    PLINT line_styles[MAX_ENTRIES], symbol_colours[MAX_ENTRIES], symbol_numbers[MAX_ENTRIES];
    PLFLT line_widths[MAX_ENTRIES], symbol_scales[MAX_ENTRIES], width, height;
    int n = 0, shown = d->nbranches < LEGEND_BRANCHES ? d->nbranches : LEGEND_BRANCHES;

    for (int k = 0; k < MAX_ENTRIES; k++) {
        text[k] = texts[k];
        text_colours[k] = COL_AXES;
        line_styles[k] = 1;
        line_widths[k] = 2.0;
        symbols[k] = MARKER;
        symbol_numbers[k] = 2; /* at both ends of the sample line */
        symbol_scales[k] = MARKER_SIZE;
        symbol_colours[k] = COL_AXES;
        line_colours[k] = COL_AXES;
    }
    for (int b = 1; b <= shown; b++, n++) {
        opt[n] = PL_LEGEND_LINE | (markers ? PL_LEGEND_SYMBOL : 0);
        snprintf(texts[n], sizeof texts[n], "branch %d", b);
        line_colours[n] = symbol_colours[n] = branch_colour(b);
    }
    if (d->nbranches > shown) {
        opt[n] = PL_LEGEND_NONE;
        snprintf(texts[n], sizeof texts[n], "+ %d more", d->nbranches - shown);
        n++;
    }
    for (int r = 0; r < d->nh; r++, n++) {
        opt[n] = PL_LEGEND_LINE;
        snprintf(texts[n], sizeof texts[n], "%s", d->label[r]);
        line_colours[n] = COL_REFERENCE;
        line_styles[n] = line_style(r);
        line_widths[n] = 1.5;
    }
    if (d->ncross) {
        opt[n] = PL_LEGEND_SYMBOL;
        snprintf(texts[n], sizeof texts[n], "crossing");
        symbols[n] = CROSSING;
        symbol_numbers[n] = 1;
        symbol_scales[n] = 1.2;
        symbol_colours[n] = COL_AXES;
        n++;
    }
    if (d->any_ambiguous) {
        opt[n] = PL_LEGEND_SYMBOL;
        snprintf(texts[n], sizeof texts[n], "ambiguous");
        symbols[n] = AMBIGUOUS;
        symbol_numbers[n] = 1;
        symbol_scales[n] = 1.0;
        symbol_colours[n] = COL_AMBIGUOUS;
        n++;
    }
    /* Upper left corner at the plot's upper right corner, moved right by the gap. */
    pllegend(&width, &height, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
             PL_POSITION_VIEWPORT | PL_POSITION_INSIDE | PL_POSITION_LEFT | PL_POSITION_TOP,
             1.0 + LEGEND_GAP, 0.0, 0.05, COL_BACKGROUND, COL_AXES, 1, 0, 1, n, opt, 0.6, 0.8,
             2.0, 0.0, text_colours, text, NULL, NULL, NULL, NULL, line_colours, line_styles,
             line_widths, symbol_colours, symbol_scales, symbol_numbers, symbols);
    return 1.0 - height; /* viewport units */
}

/* "name [rad/s]" or "name [10^e rad/s]" (PLplot text escapes). */
static void axis_label(char *buf, size_t n, const char *name, int exponent, const char *unit)
{
    if (exponent)
        snprintf(buf, n, "%s [10#u%d#d %s]", name, exponent, unit);
    else
        snprintf(buf, n, "%s [%s]", name, unit);
}

static void draw_crossings(const diagram *d)
{
    if (!d->ncross) return;
    plcol0(COL_AXES);
    plschr(0, 1.2 * CHAR_SCALE);
    plstring(d->ncross, d->cx, d->cy, CROSSING);
    plschr(0, CHAR_SCALE);
}

static void draw(const diagram *d, PLFLT *x, PLFLT *y)
{
    int markers = d->nspeeds <= MARKERS_UP_TO_SPEEDS;
    double marker_size = !markers                                      ? 0.0
                         : d->nspeeds > SMALL_MARKERS_ABOVE_SPEEDS ? 0.7 * MARKER_SIZE
                                                                   : MARKER_SIZE;
    char xlabel[64], ylabel[64];
    size_t start = 0;

    plot_set_palette(palette, N_COLOURS);
    pladv(0);
    plschr(0, CHAR_SCALE);
    plvpor(VP_X0, VP_X1, VP_Y0, VP_Y1);
    plwind(d->xmin, d->xmax, d->ymin, d->ymax);

    plcol0(COL_GRID);
    plwidth(1.0);
    plbox("g", 0.0, 0, d->log_y ? "glg" : "g", 0.0, 0);

    draw_reference_lines(d);

    /* Runs of one branch at consecutive speeds (the points are sorted that way). */
    for (size_t k = 1; k <= d->npts; k++) {
        if (k == d->npts || d->pts[k].branch != d->pts[k - 1].branch ||
            d->pts[k].ispeed != d->pts[k - 1].ispeed + 1) {
            draw_run(d->pts + start, k - start, marker_size, x, y);
            start = k;
        }
    }
    draw_ambiguous(d, x, y);
    draw_crossings(d);

    plcol0(COL_AXES);
    plwidth(1.0);
    plbox("bcnst", 0.0, 0, d->log_y ? "bcnstvl" : "bcnstv", 0.0, 0);
    axis_label(xlabel, sizeof xlabel, "hub speed #gW", d->xexp, d->unit);
    axis_label(ylabel, sizeof ylabel, "natural frequency #gw", d->yexp, d->unit);
    pllab(xlabel, ylabel, d->title);
    label_reference_lines(d, draw_legend(d, markers));
}

/* Reads the points out of c into plotted units (the unit of o, 10^exp of it on a linear axis). */
/* The data's range: speeds [smin, smax], frequencies [wmin, wmax] (plotted units). */
typedef struct data_range {
    double smin, smax, wmin, wmax;
} data_range;

/* Every finite mode point (positive ones on a log axis) into d->pts, sorted by branch and speed. */
static int collect_points(const rb_campbell *c, const plot_campbell_options *o, diagram *d, data_range *r,
                          char *err, size_t errsz)
{
    int ns = rb_campbell_speed_count(c), nm = rb_campbell_mode_count(c);
    double f = o->per_rad_s;

    *r = (data_range){INFINITY, -INFINITY, INFINITY, 0};
    d->nspeeds = ns;
    d->npts = 0;
    d->pts = ns > 0 && nm > 0 ? malloc((size_t)ns * (size_t)nm * sizeof *d->pts) : NULL;
    if (!d->pts) {
        snprintf(err, errsz, "cannot plot: %s", ns > 0 && nm > 0 ? "out of memory" : "no data");
        return -1;
    }
    for (int is = 0; is < ns; is++) {
        for (int im = 0; im < nm; im++) {
            rb_mode_point mp;
            rb_status st = rb_campbell_get(c, is, im, &mp);
            if (st != RB_OK) {
                snprintf(err, errsz, "cannot plot: reading mode %d at speed %d: %s", im + 1,
                         is + 1, rb_status_text(st));
                return -1;
            }
            r->smin = fmin(r->smin, f * mp.speed);
            r->smax = fmax(r->smax, f * mp.speed);
            if (!isfinite(mp.omega) || (d->log_y && !(mp.omega > 0)))
                continue;
            r->wmax = fmax(r->wmax, f * mp.omega);
            r->wmin = fmin(r->wmin, f * mp.omega);
            d->pts[d->npts++] = (point){mp.branch, is, mp.ambiguous != 0, f * mp.speed, f * mp.omega};
            if (mp.branch > d->nbranches)
                d->nbranches = mp.branch;
            d->any_ambiguous |= mp.ambiguous != 0;
        }
    }
    qsort(d->pts, d->npts, sizeof *d->pts, by_branch_then_speed);
    return 0;
}

/* The axes' ranges (the data's, or the window asked for) and their powers of ten; the points
   scaled to them. */
static void set_axes(const plot_campbell_options *o, const data_range *r, diagram *d)
{
    if (r->smax > r->smin) {
        d->xmin = r->smin;
        d->xmax = r->smax;
    } else { /* one speed: a window around it */
        double half = fmax(1.0, 0.1 * r->smin);
        d->xmin = fmax(0.0, r->smin - half);
        d->xmax = r->smin + half;
    }
    if (d->log_y) {
        d->ymin = r->wmin < INFINITY ? r->wmin / 1.3 : 0.1;
        d->ymax = r->wmax > 0 ? 1.3 * r->wmax : 1.0;
    } else {
        d->ymin = 0.0;
        d->ymax = r->wmax > 0 ? 1.06 * r->wmax : 1.0;
    }
    if (isfinite(o->fmin)) d->ymin = o->fmin;
    if (isfinite(o->fmax)) d->ymax = o->fmax;

    /* Plotted units: the unit, or 10^3 of it etc. for large values (linear axes). */
    d->xexp = axis_exponent(fmax(fabs(d->xmin), fabs(d->xmax)));
    d->yexp = d->log_y ? 0 : axis_exponent(d->ymax);
    double xs = pow(10.0, -d->xexp), ys = pow(10.0, -d->yexp);
    for (size_t k = 0; k < d->npts; k++) {
        d->pts[k].speed *= xs;
        d->pts[k].omega = d->log_y ? log10(d->pts[k].omega) : d->pts[k].omega * ys;
    }
    d->xmin *= xs;
    d->xmax *= xs;
    d->ymin = d->log_y ? log10(d->ymin) : d->ymin * ys;
    d->ymax = d->log_y ? log10(d->ymax) : d->ymax * ys;
}

/* The crossings to mark, in plotted units. */
static int collect_crossings(const plot_campbell_options *o, diagram *d, char *err, size_t errsz)
{
    const int nx = rb_crossings_count(o->crossings);
    double f = o->per_rad_s, xs = pow(10.0, -d->xexp), ys = pow(10.0, -d->yexp);
    d->cx = malloc((size_t)(nx ? nx : 1) * sizeof *d->cx);
    d->cy = malloc((size_t)(nx ? nx : 1) * sizeof *d->cy);
    if (!d->cx || !d->cy) {
        snprintf(err, errsz, "cannot plot: out of memory");
        return -1;
    }
    for (int i = 0; i < nx; i++) {
        rb_crossing q;
        if (rb_crossings_get(o->crossings, i, &q) != RB_OK || !(q.omega > 0)) continue;
        d->cx[d->ncross] = f * q.speed * xs;
        d->cy[d->ncross++] = d->log_y ? log10(f * q.omega) : f * q.omega * ys;
    }
    return 0;
}

static int collect(const rb_campbell *c, const plot_campbell_options *o, diagram *d, char *err, size_t errsz)
{
    data_range r;
    if (collect_points(c, o, d, &r, err, errsz) != 0)
        return -1;
    set_axes(o, &r, d);
    return collect_crossings(o, d, err, errsz);
}

/* The harmonic lines and their labels. */
static void set_harmonics(const plot_campbell_options *o, diagram *d)
{
    static const int defaults[2] = {1, 2};
    const int *h = o->nharmonics > 0 ? o->harmonics : defaults;
    d->nh = o->nharmonics > 0 ? o->nharmonics : 2;
    if (d->nh > MAX_HARMONIC_LINES) d->nh = MAX_HARMONIC_LINES;
    for (int r = 0; r < d->nh; r++) {
        d->harmonic[r] = h[r];
        if (h[r] == 1)
            snprintf(d->label[r], sizeof d->label[r], "1P: #gw = #gW");
        else
            snprintf(d->label[r], sizeof d->label[r], "%dP: #gw = %d#gW", h[r], h[r]);
    }
}

int plot_campbell(atomic_file *out, const rb_campbell *c, const char *title, char *err,
                  size_t errsz)
{
    plot_campbell_options o;
    plot_campbell_options_default(&o);
    return plot_campbell_ex(out, c, title, &o, err, errsz);
}

int plot_campbell_ex(atomic_file *out, const rb_campbell *c, const char *title,
                     const plot_campbell_options *o, char *err, size_t errsz)
{
    const char *path = atomic_file_path(out);
    diagram d = {0};
    PLFLT *x = NULL, *y = NULL;
    int rc = -1;

    d.title = title;
    d.unit = o->unit ? o->unit : "rad/s";
    d.log_y = o->log_frequency;
    set_harmonics(o, &d);
    if (plot_format_of(path) == PLOT_FORMAT_UNKNOWN) {
        snprintf(err, errsz, "cannot plot to '%s': the name must end in .png or .svg", path);
        return -1;
    }
    if (collect(c, o, &d, err, errsz) != 0)
        goto done;
    x = malloc((d.npts ? d.npts : 1) * sizeof *x);
    y = malloc((d.npts ? d.npts : 1) * sizeof *y);
    if (!x || !y) {
        snprintf(err, errsz, "cannot plot: out of memory");
        goto done;
    }

    if (plot_page_begin(out, PLOT_PAGE_WIDTH, PLOT_PAGE_HEIGHT, err, errsz) != 0)
        goto done;
    draw(&d, x, y);
    if (plot_page_end(out, err, errsz) != 0)
        goto done;
    rc = 0;
done:
    free(x);
    free(y);
    free(d.pts);
    free(d.cx);
    free(d.cy);
    return rc;
}
