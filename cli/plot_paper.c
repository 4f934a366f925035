/* The figures of `rotbeam paper` with PLplot (see plot_paper.h; the set-up is plot_common.c's). */
#include <math.h>
#include <plplot.h>
#include <stdio.h>
#include <stdlib.h>

#include "atomic_file.h"
#include "plot_common.h"
#include "plot_paper.h"

#define CHAR_SCALE 0.9 /* of PLplot's default character height */
/* The plot on the page (normalised coordinates); the legend goes below it, at the foot. */
#define VP_X0 0.085
#define VP_X1 0.97
#define VP_Y0 0.27     /* with up to LEGEND_ROWS curves; each further one raises it LEGEND_ROW */
#define LEGEND_ROWS 3
#define LEGEND_ROW 0.045
#define VP_Y1 0.88
#define LEGEND_FOOT 0.03 /* page heights between the legend and the foot of the page */
#define LEGEND_TEXT 0.68 /* legend text height, of the default (pllegend ignores plschr) */
#define CURVE_WIDTH 1.5
#define Y_MARGIN 1.10     /* y window: this times the largest |v| */
#define CLAMP_WINDOWS 50  /* clipped curves: values beyond this many windows are pulled in */

enum { COL_BACKGROUND, COL_AXES, COL_GRID, COL_ZERO, COL_DASHED, COL_SOLID, COL_OTHER, COL_TUNED, N_COLOURS };
static const int palette[N_COLOURS][3] = {
    {255, 255, 255}, /* background */
    {0, 0, 0},       /* axes, text */
    {228, 228, 228}, /* grid */
    {170, 170, 170}, /* the line y = 0 */
    {0, 0, 0},       /* case 1: black, dashed, as in the paper */
    {0, 114, 178},   /* case 2: blue (Okabe & Ito) */
    {213, 94, 0},    /* further cases: vermillion */
    {0, 158, 115},   /* tuned gains: bluish green (Okabe & Ito) */
};

/* Colour and PLplot line style (pllsty) of each style. */
static const struct {
    int colour, line_style;
} styles[] = {
    [PAPER_DASHED] = {COL_DASHED, 2},
    [PAPER_SOLID] = {COL_SOLID, 1},
    [PAPER_OTHER] = {COL_OTHER, 4},
    [PAPER_TUNED] = {COL_TUNED, 1},
};

/* The y half-window [mm]: Y_MARGIN times the largest finite |v| of the curves not clipped (of
 * all curves when every one is clipped), 1 mm when there is nothing. */
static double half_window(const paper_figure *f)
{
    double m = 0;
    int any_unclipped = 0;
    for (int c = 0; c < f->ncurves; c++)
        any_unclipped |= !f->curves[c].clipped;
    for (int c = 0; c < f->ncurves; c++) {
        const paper_curve *k = &f->curves[c];
        if (any_unclipped && k->clipped)
            continue;
        for (size_t i = 0; i < k->n; i++)
            if (isfinite(k->v[i]) && fabs(k->v[i]) > m)
                m = fabs(k->v[i]);
    }
    return m > 0 ? Y_MARGIN * m : 1.0;
}

/* Draws the runs of finite points of one curve; values beyond `clamp` in magnitude are pulled
 * in to it (PLplot clips lines at the window, but huge numbers spoil its arithmetic). */
static void draw_curve(const paper_curve *k, double clamp, PLFLT *x, PLFLT *y)
{
    PLINT n = 0;
    plcol0(styles[k->style].colour);
    pllsty(styles[k->style].line_style);
    plwidth(CURVE_WIDTH);
    for (size_t i = 0; i <= k->n; i++) {
        if (i < k->n && isfinite(k->v[i]) && isfinite(k->t[i])) {
            x[n] = k->t[i];
            y[n] = fmax(-clamp, fmin(clamp, k->v[i]));
            n++;
            continue;
        }
        if (n >= 2)
            plline(n, x, y);
        n = 0;
    }
    pllsty(1);
}

/* For a clipped curve: where it first leaves the window, a note in its colour along the edge it
 * crosses ("case 2 off scale from t = 0.12 s"). */
static void note_off_scale(const paper_curve *k, double ywin, double t_end)
{
    char note[160];
    size_t i = 0;
    int up;
    while (i < k->n && !(isfinite(k->v[i]) && fabs(k->v[i]) > ywin))
        i++;
    if (i == k->n || !k->name)
        return;
    up = k->v[i] > 0;
    snprintf(note, sizeof note, "%s off scale from t = %.3g s %s", k->name, k->t[i],
             up ? "#[0x2191]" : "#[0x2193]");
    plcol0(styles[k->style].colour);
    plschr(0, 0.75 * CHAR_SCALE);
    /* Just inside the window, left-aligned a little right of where it leaves. */
    plptex(k->t[i] + 0.01 * t_end, up ? 0.93 * ywin : -0.93 * ywin, 1.0, 0.0, 0.0, note);
    plschr(0, CHAR_SCALE);
}

static void draw_legend(const paper_figure *f)
{
    const char *text[PAPER_MAX_CURVES];
    PLINT opt[PAPER_MAX_CURVES], text_colours[PAPER_MAX_CURVES], line_colours[PAPER_MAX_CURVES];
    PLINT line_styles[PAPER_MAX_CURVES];
    PLFLT line_widths[PAPER_MAX_CURVES], width, height;

    for (int c = 0; c < f->ncurves; c++) {
        opt[c] = PL_LEGEND_LINE;
        text[c] = f->curves[c].label ? f->curves[c].label : "";
        text_colours[c] = COL_AXES;
        line_colours[c] = styles[f->curves[c].style].colour;
        line_styles[c] = styles[f->curves[c].style].line_style;
        line_widths[c] = 2.0;
    }
    /* At the foot of the page, centred (the plot leaves room for it). */
    plschr(0, 0.8 * CHAR_SCALE);
    pllegend(&width, &height, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
             PL_POSITION_SUBPAGE | PL_POSITION_INSIDE | PL_POSITION_BOTTOM, 0.0,
             LEGEND_FOOT, 0.06, COL_BACKGROUND, COL_AXES, 1, 0, 1, f->ncurves, opt, 0.8, LEGEND_TEXT, 2.3,
             0.0, text_colours, text, NULL, NULL, NULL, NULL, line_colours, line_styles,
             line_widths, NULL, NULL, NULL, NULL);
    plschr(0, CHAR_SCALE);
}

static void draw(const paper_figure *f, double ywin, PLFLT *x, PLFLT *y)
{
    double t_end = f->t_end > 0 && isfinite(f->t_end) ? f->t_end : 1.0;

    plot_set_palette(palette, N_COLOURS);
    pladv(0);
    plschr(0, CHAR_SCALE);
    plvpor(VP_X0, VP_X1,
           VP_Y0 + LEGEND_ROW * (f->ncurves > LEGEND_ROWS ? f->ncurves - LEGEND_ROWS : 0), VP_Y1);
    plwind(0.0, t_end, -ywin, ywin);

    plcol0(COL_GRID);
    plwidth(1.0);
    plbox("g", 0.0, 0, "g", 0.0, 0);
    {
        PLFLT zx[2] = {0.0, t_end}, zy[2] = {0.0, 0.0};
        plcol0(COL_ZERO);
        plline(2, zx, zy);
    }
    for (int c = 0; c < f->ncurves; c++)
        draw_curve(&f->curves[c], CLAMP_WINDOWS * ywin, x, y);
    for (int c = 0; c < f->ncurves; c++)
        if (f->curves[c].clipped)
            note_off_scale(&f->curves[c], ywin, t_end);

    plcol0(COL_AXES);
    plwidth(1.0);
    plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
    plmtex("l", 4.2, 0.5, 0.5, "tip deflection [mm]");
    plmtex("b", 3.0, 0.5, 0.5, "time t [s]");
    plmtex("t", f->subtitle ? 3.2 : 1.4, 0.5, 0.5, f->title ? f->title : "");
    if (f->subtitle) {
        plschr(0, 0.8 * CHAR_SCALE);
        plmtex("t", 1.3, 0.5, 0.5, f->subtitle);
        plschr(0, CHAR_SCALE);
    }
    draw_legend(f);
}

int plot_paper(atomic_file *out, const paper_figure *fig, char *err, size_t errsz)
{
    size_t most = 1;
    PLFLT *x = NULL, *y = NULL;
    int rc = -1;

    if (fig->ncurves < 1 || fig->ncurves > PAPER_MAX_CURVES) {
        snprintf(err, errsz, "cannot plot to '%s': %d curves (1 to %d can be drawn)",
                 atomic_file_path(out), fig->ncurves, PAPER_MAX_CURVES);
        return -1;
    }
    for (int c = 0; c < fig->ncurves; c++)
        if (fig->curves[c].n > most)
            most = fig->curves[c].n;
    x = malloc(most * sizeof *x);
    y = malloc(most * sizeof *y);
    if (!x || !y) {
        snprintf(err, errsz, "cannot plot: out of memory");
        goto done;
    }
    if (plot_page_begin(out, PLOT_PAGE_WIDTH, PLOT_PAGE_HEIGHT, err, errsz) != 0)
        goto done;
    draw(fig, half_window(fig), x, y);
    if (plot_page_end(out, err, errsz) != 0)
        goto done;
    rc = 0;
done:
    free(x);
    free(y);
    return rc;
}
