/* What `rotbeam paper` prints and writes from a finished study (see paper_report.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "paper_report.h"

static const char *const hub_name[2] = {"clamped", "free"};

/* A CSV field for a double (+ 0.0 turns -0 into 0); empty for NaN. */
static const char *field(char buf[CSV_DOUBLE_SIZE], double x)
{
    if (isnan(x)) {
        buf[0] = '\0';
        return buf;
    }
    return csv_double(buf, x + 0.0);
}

double paper_output_time(const paper_study *s, long k)
{
    char buf[40];
    snprintf(buf, sizeof buf, "%.12g", (double)k * s->o.step);
    return strtod(buf, NULL);
}

void paper_speed_text(char *buf, size_t n, double speed) { snprintf(buf, n, "%g", speed); }

static const char *gains_word(const paper_study *s) { return s->is_paper ? "paper's" : "model's"; }

/* "xi_f 0.02, omega_f 4.30 rad/s, gain 1.0, patch L/10" */
static void ppf_text(const paper_study *s, char *buf, size_t n)
{
    const rb_control_options *c = &s->o.control;
    if (s->is_paper)
        snprintf(buf, n, "xi_f 0.02, omega_f 4.30 rad/s, gain 1.0, patch L/10");
    else
        snprintf(buf, n, "xi_f %g, omega_f %.4g rad/s, gain %g, patch 0 .. %g m", c->ppf_damping,
                 c->ppf_frequency, c->ppf_gain, c->ppf_patch_length);
}

void paper_controllers_text(const paper_study *s, char *buf, size_t n)
{
    if (s->o.control.sample_time > 0)
        snprintf(buf, n, "digital controllers (sample time %g s, delay %g s)", s->o.control.sample_time,
                 s->o.control.delay);
    else
        snprintf(buf, n, "ideal (continuous) controllers");
}

void paper_print_header(const paper_study *s)
{
    char ppf[160], ctl[120];
    ppf_text(s, ppf, sizeof ppf);
    paper_controllers_text(s, ctl, sizeof ctl);
    printf("rotbeam paper: Section 4.2 of Yang, Jiang & Chen (J. Sound Vib. 274, 2004), %s\n"
           "  simplified model (Eqs. 47-48), %d elements; %g mm tip pluck, %g s, output every %g s,\n"
           "  rtol %g, atol %g; %s\n"
           "  case 1: PPF only (%s), prescribed speed\n"
           "  case 2: PPF + MEF with the %s gains, hub free about the constant reference\n"
           "  case 2b: where case 2 is unstable: same g1, g2, g3 = %g x the largest stable g3\n\n",
           s->system, s->p.elements, 1e3 * s->o.tip_deflection, s->o.duration, s->o.step, s->o.rtol, s->o.atol,
           ctl, ppf, gains_word(s), s->o.g3_margin);
}

static double freq(const paper_study *s, int h, int ifs, int m, int sim)
{
    double w = NAN;
    rb_paper_get_frequency(s->lib, (rb_hub_bc)h, ifs, m, sim, &w);
    return w;
}

static double freq_speed(const paper_study *s, int ifs) { return ifs ? s->o.speeds[ifs - 1].speed : 0.0; }

int paper_write_frequencies(FILE *f, void *ctx)
{
    const paper_study *s = ctx;
    char a[CSV_DOUBLE_SIZE], b[CSV_DOUBLE_SIZE], c[CSV_DOUBLE_SIZE], d[CSV_DOUBLE_SIZE];
    fputs("hub,speed_rad_s,mode,frequency_rad_s,frequency_hz,frequency_sim_mesh_rad_s\n", f);
    for (int h = 0; h < 2; h++)
        for (int is = 0; is <= s->o.nspeeds; is++)
            for (int m = 0; m < s->o.freq_modes; m++)
                fprintf(f, "%s,%s,%d,%s,%s,%s\n", hub_name[h], field(a, freq_speed(s, is)), m + 1,
                        field(b, freq(s, h, is, m, 0)), field(c, freq(s, h, is, m, 0) / (2 * M_PI)),
                        field(d, freq(s, h, is, m, 1)));
    return 0;
}

void paper_print_frequencies(const paper_study *s)
{
    double worst = 0;
    int worst_mode = 0;
    printf("Natural frequencies [rad/s], in-plane bending, simplified model, %d elements\n", s->o.freq_elements);
    printf("  %-8s %13s", "hub", "speed [rad/s]");
    for (int m = 0; m < s->o.freq_modes; m++)
        printf("  %9s%d", "mode ", m + 1);
    printf("\n");
    for (int h = 0; h < 2; h++) {
        for (int is = 0; is <= s->o.nspeeds; is++) {
            printf("  %-8s %13g", hub_name[h], freq_speed(s, is));
            for (int m = 0; m < s->o.freq_modes; m++) {
                double r = fabs(freq(s, h, is, m, 1) / freq(s, h, is, m, 0) - 1);
                printf("  %10.4f", freq(s, h, is, m, 0));
                if (r > worst) {
                    worst = r;
                    worst_mode = m + 1;
                }
            }
            printf("\n");
        }
    }
    if (s->is_paper)
        printf("  (paper: first clamped frequency at rest 4.30 rad/s = omega_f of the PPF filter.\n");
    else
        printf("  (the PPF filter frequency omega_f is %.4g rad/s.\n", s->o.control.ppf_frequency);
    printf("  The %d-element mesh of the simulations is within %.2g %% of these; the largest\n"
           "  difference is in mode %d.)\n\n",
           s->p.elements, 100 * worst, worst_mode);
}

/* ---- summary ------------------------------------------------------------------------------ */

const char *paper_run_word(const rb_paper_case *c)
{
    if (!c->simulated)
        return "not run";
    if (c->cancelled)
        return "cancelled";
    return c->diverged ? "diverged" : c->stopped ? "stopped" : "complete";
}

int paper_run_complete(const rb_paper_case *c)
{
    return c->simulated && !c->cancelled && !c->diverged && !c->stopped;
}

static const char *control_name(rb_paper_kind k) { return k == RB_PAPER_CASE_1 ? "PPF" : "PPF+MEF"; }

static void note_stop(const rb_paper_case *c, char *buf, size_t n)
{
    if (!c->simulated)
        snprintf(buf + strlen(buf), n - strlen(buf), "%sthe study was interrupted before this run started",
                 buf[0] ? "; " : "");
    else if (c->cancelled)
        snprintf(buf + strlen(buf), n - strlen(buf),
                 "%sthe study was interrupted: the run was cancelled at t = %.4g s (its rows so far kept)",
                 buf[0] ? "; " : "", c->t_stop);
    else if (c->stopped)
        snprintf(buf + strlen(buf), n - strlen(buf), "%sthe run stopped at t = %.4g s: %s", buf[0] ? "; " : "",
                 c->t_stop, c->over_limit ? "|tip deflection| exceeded the beam length" : c->message);
}

/* The note of a case (no commas: it goes into a CSV cell). */
static void case_note(const paper_study *s, int is, const rb_paper_case *c, char *buf, size_t n)
{
    const rb_paper_speed_result *r = &s->sr[is];
    buf[0] = '\0';
    if (c->kind == RB_PAPER_CASE_2 && c->verdict == RB_UNSTABLE) {
        if (isfinite(r->g3_largest))
            snprintf(buf, n, "%s gains: ideal loop UNSTABLE - g3 = %g is above the largest stable g3 = %.4g%s",
                     gains_word(s), c->options.control.mef_g3, r->g3_largest,
                     c->inertia < 0 ? " (effective hub inertia < 0)" : "");
        else
            snprintf(buf, n, "%s gains: ideal loop UNSTABLE", gains_word(s));
    } else if (c->kind == RB_PAPER_CASE_2B) {
        snprintf(buf, n, "g3 = %g x the largest stable g3 = %.4g", s->o.g3_margin, r->g3_largest);
    } else if (c->kind == RB_PAPER_CASE_TUNED) {
        snprintf(buf, n,
                 "MEF gains of rotbeam tune at this speed (objective damping of the %d lowest modes; "
                 "%d starts): %.4g against %.4g for the %s gains (%s)",
                 s->o.tune_modes, s->o.tune_starts, r->tuned_eval.damping, r->paper_eval.damping, gains_word(s),
                 rb_verdict_name(r->paper_eval.verdict));
    } else if (c->verdict == RB_MARGINAL) {
        snprintf(buf, n, "marginal: the least damped mode (%.4g rad/s) is undamped (no structural damping)",
                 c->zeta_frequency);
    }
    note_stop(c, buf, n);
    for (char *q = buf; *q; q++)
        if (*q == ',' || *q == '"' || *q == '\n')
            *q = *q == ',' ? ';' : ' ';
}

#define SUMMARY_HEADER                                                                                 \
    "speed_rad_s,figure,case,control,hub,ppf_gain,ppf_damping,ppf_frequency_rad_s,mef_g1_n_m_per_rad,"  \
    "mef_g2_n_m_s_per_rad,mef_g3,verdict,least_damping_ratio,least_damped_frequency_rad_s,"            \
    "damping_ratio_lowest_modes,effective_hub_inertia_kg_m2,max_abs_tip_30_40s_mm,tip_mean_30_40s_mm," \
    "tip_oscillation_30_40s_mm,stopped_at_s,run,note\n"

static void summary_row(FILE *f, const paper_study *s, int is, const rb_paper_case *c)
{
    char b[15][CSV_DOUBLE_SIZE], fig[16] = "", note[1024];
    const rb_control_options *co = &c->options.control;
    int mef = co->mef_enabled, done = paper_run_complete(c);
    if (s->o.speeds[is].figure > 0)
        snprintf(fig, sizeof fig, "%d", s->o.speeds[is].figure);
    case_note(s, is, c, note, sizeof note);
    /* Numbers or empty cells (NaN for pandas and MATLAB); the word is in `run`. */
    fprintf(f, "%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s\n",
            field(b[0], c->speed), fig, rb_paper_kind_name(c->kind), control_name(c->kind),
            mef ? "free" : "prescribed", field(b[1], co->ppf_gain), field(b[2], co->ppf_damping),
            field(b[3], co->ppf_frequency), field(b[4], mef ? co->mef_g1 : NAN), field(b[5], mef ? co->mef_g2 : NAN),
            field(b[6], mef ? co->mef_g3 : NAN), rb_verdict_name(c->verdict), field(b[7], c->zeta),
            field(b[8], c->zeta_frequency), field(b[9], c->zeta_lowest), field(b[10], c->inertia),
            field(b[11], done ? 1e3 * c->max_tip : NAN), field(b[12], done ? 1e3 * c->tip_mean : NAN),
            field(b[13], done ? 1e3 * c->tip_amplitude : NAN), field(b[14], done ? NAN : c->t_stop),
            paper_run_word(c), note);
}

int paper_write_summary(FILE *f, void *ctx)
{
    const paper_study *s = ctx;
    fputs(SUMMARY_HEADER, f);
    for (int is = 0; is < s->o.nspeeds; is++)
        for (int k = 0; k < RB_PAPER_KINDS; k++)
            if (PAPER_CASE(s, is, k)->used)
                summary_row(f, s, is, PAPER_CASE(s, is, k));
    return 0;
}

static void summary_line(const paper_study *s, int is, const rb_paper_case *c)
{
    const rb_control_options *co = &c->options.control;
    char g1[16] = "-", g2[16] = "-", g3[16] = "-", ie[16] = "-", osc[16] = "-", tip[64], fig[16] = "-";
    if (co->mef_enabled) {
        snprintf(g1, sizeof g1, "%.4g", co->mef_g1);
        snprintf(g2, sizeof g2, "%.4g", co->mef_g2);
        snprintf(g3, sizeof g3, "%.4g", co->mef_g3);
    }
    if (s->o.speeds[is].figure > 0)
        snprintf(fig, sizeof fig, "%d", s->o.speeds[is].figure);
    if (isfinite(c->inertia))
        snprintf(ie, sizeof ie, "%.3g", c->inertia);
    if (c->diverged)
        snprintf(tip, sizeof tip, "diverged at t = %.3g s", c->t_stop);
    else if (c->stopped)
        snprintf(tip, sizeof tip, "stopped at t = %.3g s (loop not unstable!)", c->t_stop);
    else
        snprintf(tip, sizeof tip, "%.4g", 1e3 * c->max_tip);
    if (!c->diverged && !c->stopped)
        snprintf(osc, sizeof osc, "%.3g", 1e3 * c->tip_amplitude);
    printf("  %-5g %-3s %-5s %-7s %5s %5s %7s  %-8s %10.2g %10.4g %9s %9s  %s\n", c->speed, fig,
           rb_paper_kind_name(c->kind), control_name(c->kind), g1, g2, g3, rb_verdict_name(c->verdict), c->zeta,
           c->zeta_frequency, ie, osc, tip);
}

void paper_print_summary(const paper_study *s)
{
    printf("Summary: every case starts from a %g mm static tip pluck; max |tip| over %g-%g s\n",
           1e3 * s->o.tip_deflection, s->o.window_start, s->o.duration);
    printf("  %-5s %-3s %-5s %-7s %5s %5s %7s  %-8s %10s %10s %9s %9s  %s\n", "speed", "fig", "case", "control",
           "g1", "g2", "g3", "verdict", "least zeta", "at [rad/s]", "I_eff", "osc [mm]", "max |tip| [mm]");
    for (int is = 0; is < s->o.nspeeds; is++)
        for (int k = 0; k < RB_PAPER_KINDS; k++)
            if (PAPER_CASE(s, is, k)->used)
                summary_line(s, is, PAPER_CASE(s, is, k));
    printf("  (I_eff: effective hub inertia of the closed loop [kg m^2], I_h + I_b - (1 + g3)\n"
           "  C_v M^-1 C_v^T; it must stay positive. osc: the oscillation about the drift over\n"
           "  %g-%g s, half the peak-to-peak of the tip deflection minus its least-squares\n"
           "  straight line over the window (max |tip| also counts a slow offset or drift).\n"
           "  'marginal': the least damped eigenvalue is an undamped high finite-element mode on\n"
           "  the imaginary axis - the model has no structural damping.)\n\n",
           s->o.window_start, s->o.duration);
}

/* The speed's MEF gains against tuned ones, one line per speed (stdout, README). */
void paper_tuning_lines(FILE *f, const paper_study *s)
{
    if (!s->o.tune)
        return;
    fprintf(f,
            "%s MEF gains against tuned ones (rotbeam tune of g1, g2, g3 at each speed: the\n"
            "least damping ratio of the %d lowest non-rigid closed-loop modes, stable at that speed,\n"
            "default bounds, %d starts, at most %d evaluations each; PPF as in case 2):\n",
            s->is_paper ? "Paper's" : "Model's", s->o.tune_modes, s->o.tune_starts, s->o.tune_max_evals);
    for (int is = 0; is < s->o.nspeeds; is++) {
        const rb_paper_speed *sp = &s->o.speeds[is];
        const rb_paper_speed_result *r = &s->sr[is];
        fprintf(f, "  %-4g rad/s: %s (%g, %g, %g) zeta = %-9.4g %-8s | ", sp->speed, s->is_paper ? "paper" : "model",
                sp->g1, sp->g2, sp->g3, r->paper_eval.damping + 0.0, rb_verdict_name(r->paper_eval.verdict));
        if (r->tune_found)
            fprintf(f, "tuned (%.4g, %.4g, %.4g) zeta = %.4g %s\n", r->tuned[0], r->tuned[1], r->tuned[2],
                    r->tuned_eval.damping + 0.0, rb_verdict_name(r->tuned_eval.verdict));
        else
            fprintf(f, "tuned: no stable gains within the bounds\n");
    }
    fprintf(f,
            "  (g3 upper bound 0.99 x (I_h + I_b)/(C_v M^-1 C_v^T) - 1 = %.4g; the tuned case is\n"
            "  also simulated: 'tuned' in summary.csv, speed_*.csv and the figures)\n\n",
            s->sr[0].tune_upper[2]);
}

/* "4.23 mm" for a complete run. */
static void tip_words(const rb_paper_case *c, char *buf, size_t n) { snprintf(buf, n, "%.4g mm", 1e3 * c->max_tip); }

/* The line under a complete run's finding: its oscillation about the drift. */
static void oscillation_line(FILE *f, const rb_paper_case *c)
{
    fprintf(f, "      (oscillation about the drift %.3g mm, mean %.3g mm)\n", 1e3 * c->tip_amplitude,
            1e3 * c->tip_mean + 0.0);
}

static void finding_2b(FILE *f, const paper_study *s, int is, const rb_paper_case *cb)
{
    const rb_paper_speed_result *r = &s->sr[is];
    char tip[128];
    if (cb->used && (cb->diverged || cb->stopped)) {
        fprintf(f, "    Case 2b, g3 = %g x %.4f = %.4f: %s loop; the run stopped at t = %.3g s.\n", s->o.g3_margin,
                r->g3_largest, cb->options.control.mef_g3, rb_verdict_name(cb->verdict), cb->t_stop);
    } else if (cb->used) {
        tip_words(cb, tip, sizeof tip);
        fprintf(f, "    Case 2b, g3 = %g x %.4f = %.4f: %s loop, %s over %g-%g s.\n", s->o.g3_margin, r->g3_largest,
                cb->options.control.mef_g3, rb_verdict_name(cb->verdict), tip, s->o.window_start, s->o.duration);
        oscillation_line(f, cb);
    } else {
        fprintf(f, "    No case 2b: %s.\n",
                r->g3_unstable_at_zero ? "the loop is unstable already with g3 = 0" : "no stable g3 was found");
    }
}

static void finding_unstable(FILE *f, const paper_study *s, int is, const rb_paper_case *c2)
{
    const rb_paper_speed *sp = &s->o.speeds[is];
    char tip[128];
    fprintf(f, "    The %s MEF gains (%g, %g, %g) make the ideal closed loop UNSTABLE:\n", gains_word(s), sp->g1,
            sp->g2, sp->g3);
    if (isfinite(s->sr[is].g3_largest))
        fprintf(f, "    g3 = %g exceeds the largest stable g3 = %.4f", sp->g3, s->sr[is].g3_largest);
    else
        fprintf(f, "    g3 = %g is too large", sp->g3);
    if (isfinite(c2->inertia))
        fprintf(f, " (effective hub inertia %.3g kg m^2)", c2->inertia);
    fprintf(f, ".\n");
    if (c2->diverged || c2->stopped) {
        fprintf(f, "    Case 2 was run anyway: it diverged at t = %.3g s.\n", c2->t_stop);
    } else {
        tip_words(c2, tip, sizeof tip);
        fprintf(f, "    Case 2 was run anyway: it reached %g s (%s over %g-%g s).\n", s->o.duration, tip,
                s->o.window_start, s->o.duration);
        oscillation_line(f, c2);
    }
    finding_2b(f, s, is, PAPER_CASE(s, is, RB_PAPER_CASE_2B));
}

/* The findings in words, to stdout and README.txt; one item per speed, in speed order. */
void paper_findings(FILE *f, const paper_study *s)
{
    fprintf(f, "Findings:\n");
    for (int is = 0; is < s->o.nspeeds; is++) {
        const rb_paper_speed *sp = &s->o.speeds[is];
        const rb_paper_case *c1 = PAPER_CASE(s, is, RB_PAPER_CASE_1), *c2 = PAPER_CASE(s, is, RB_PAPER_CASE_2);
        char fig[32] = "", tip[128];
        if (sp->figure > 0)
            snprintf(fig, sizeof fig, " (Fig. %d)", sp->figure);
        if (c1->diverged || c1->stopped)
            fprintf(f, "  - %g rad/s%s: PPF alone (case 1, %s) stopped at t = %.3g s.\n", sp->speed, fig,
                    rb_verdict_name(c1->verdict), c1->t_stop);
        else {
            tip_words(c1, tip, sizeof tip);
            fprintf(f, "  - %g rad/s%s: PPF alone (case 1, %s) leaves %s over %g-%g s.\n", sp->speed, fig,
                    rb_verdict_name(c1->verdict), tip, s->o.window_start, s->o.duration);
            oscillation_line(f, c1);
        }
        if (c2->verdict == RB_UNSTABLE) {
            finding_unstable(f, s, is, c2);
        } else if (c2->diverged || c2->stopped) {
            fprintf(f, "    The %s MEF gains (%g, %g, %g) give a %s loop, but the run stopped at t = %.3g s.\n",
                    gains_word(s), sp->g1, sp->g2, sp->g3, rb_verdict_name(c2->verdict), c2->t_stop);
        } else {
            tip_words(c2, tip, sizeof tip);
            fprintf(f, "    The %s MEF gains (%g, %g, %g) give a %s loop: %s.\n", gains_word(s), sp->g1, sp->g2,
                    sp->g3, rb_verdict_name(c2->verdict), tip);
            oscillation_line(f, c2);
        }
    }
}

/* ---- per-speed files ---------------------------------------------------------------------- */

int paper_write_speed(FILE *f, void *ctx)
{
    const paper_speed_ctx *x = ctx;
    const paper_study *s = x->s;
    const double *tip[RB_PAPER_KINDS];
    long n[RB_PAPER_KINDS], rows = 0;
    char buf[CSV_DOUBLE_SIZE];

    /* A column for every case of the speed; one not run (an interrupted study) has no cells. */
    fputs("t_s", f);
    for (int k = 0; k < RB_PAPER_KINDS; k++) {
        int used = PAPER_CASE(s, x->ispeed, k)->used;
        n[k] = 0;
        tip[k] = used ? rb_paper_tip(s->lib, x->ispeed, k, &n[k]) : NULL;
        if (used)
            fprintf(f, ",tip_case%s_mm", rb_paper_kind_name(k));
        rows = n[k] > rows ? n[k] : rows;
    }
    fputc('\n', f);
    for (long r = 0; r < rows; r++) {
        fputs(field(buf, paper_output_time(s, r)), f);
        for (int k = 0; k < RB_PAPER_KINDS; k++) {
            if (!PAPER_CASE(s, x->ispeed, k)->used)
                continue;
            fputc(',', f);
            if (tip[k] && r < n[k] && isfinite(tip[k][r]))
                fputs(field(buf, 1e3 * tip[k][r]), f);
        }
        fputc('\n', f);
    }
    return 0;
}

/* ---- README.txt --------------------------------------------------------------------------- */

int paper_write_readme(FILE *f, void *ctx)
{
    const paper_study *s = ctx;
    char ppf[160], ctl[120];
    ppf_text(s, ppf, sizeof ppf);
    paper_controllers_text(s, ctl, sizeof ctl);
    fprintf(f,
            "rotbeam %s - the study of Section 4.2 of Yang, Jiang & Chen, J. Sound Vib. 274 (2004)\n"
            "\n"
            "System: %s.\n"
            "Model: the simplified model of Eqs. 47-48 (transverse bending in the plane of\n"
            "rotation + hub), %d cubic Hermite elements (a node at the piezo patch end).\n"
            "Every run: %g mm static tip pluck at t = 0, %g s, output every %g s, rtol %g,\n"
            "atol %g. Case 1 = PPF only (%s),\n"
            "hub at the prescribed constant speed. Case 2 = PPF + MEF (Eq. 51) with the %s\n"
            "gains, hub free about the constant reference speed.\n"
            "Case 2b (only where case 2 is unstable) = case 2 with g3 = %g x the largest g3 for\n"
            "which the ideal loop is not unstable (bisection on the closed-loop eigenvalues).\n"
            "Case tuned = case 2 with the MEF gains of rotbeam tune at that speed (see below).\n"
            "Both controllers: %s.\n"
            "A run counts as diverged when the integrator stops or |tip| exceeds the beam\n"
            "length. The frequency table uses %d elements (frequency_sim_mesh_rad_s: the\n"
            "%d-element values of the simulated model). Over %g-%g s: max |tip|, the mean tip\n"
            "deflection, and the oscillation about the drift = half the peak-to-peak of the tip\n"
            "deflection minus its least-squares straight line over the window.\n"
            "\n"
            "Files: frequencies.csv, speed_<S>.csv (tip deflections [mm]; empty cells after a\n"
            "diverged run stopped), %s_speed_<S>.png (case 1 dashed, case 2 solid, case 2b\n"
            "long dashes, tuned dash-dotted with markers; a second panel shows the first 5 s),\n"
            "summary.csv (per speed and case).\n"
            "\n",
            rb_version(), s->is_paper ? "Table 1 (rb_params_default, with the errata of the reading notes)" : s->system,
            s->p.elements, 1e3 * s->o.tip_deflection, s->o.duration, s->o.step, s->o.rtol, s->o.atol, ppf,
            gains_word(s), s->o.g3_margin, ctl, s->o.freq_elements, s->p.elements, s->o.window_start, s->o.duration,
            s->is_paper ? "fig<N>" : "tip");
    paper_tuning_lines(f, s);
    paper_findings(f, s);
    return 0;
}
