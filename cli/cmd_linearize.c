/*
 * rotbeam linearize: the open-loop plant (rb_plant) linearised about the steady spin, written as
 * the state-space matrices A, B, C, D (plain CSV) and a description plant.txt in a directory,
 * for external control-design tools (Octave/MATLAB, python-control).
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include "atomic_file.h"
#include "outputs.h"
#include "cli.h"
#include "cmdline.h"
#include "csv.h"
#include "dirs.h"
#include "model_args.h"
#include "plant_out.h"
#include "table_out.h"

static const char usage[] =
    "Usage: rotbeam linearize [MODEL.ini] [options] -o DIR\n"
    "\n"
    "The open-loop plant of the beam on its free hub, linearised about the steady spin\n"
    "at motion.speed (for a spin-up profile: its final speed), as the state-space model\n"
    "    x' = A x + B u,   y = C x + D u\n"
    "for control design in other tools. The state x is the deviation from the steady\n"
    "spin: the generalized coordinates q, then their rates. Inputs u: the hub torque\n"
    "and the piezo moment at the patch end x = ppf.patch_length [N m]. Outputs y: the\n"
    "tip deflection [m], the piezo sensor theta(l_p) [rad] and the root torque\n"
    "S0 R - M0 [N m]. No controller is applied (the ppf.* and mef.* gains are not\n"
    "used; ppf.patch_length places the piezo patch). MODEL.ini is read on top of the\n"
    "built-in defaults (see 'rotbeam keys'); options may come before or after it.\n"
    "\n"
    "Options (--opt VALUE and --opt=VALUE both work):\n"
    "  -o, --output DIR   the directory to write to (required); made if missing;\n"
    "                     or FILE.mat: one MATLAB/Octave file with A, B, C, D and the\n"
    "                     names as cell arrays state_names, input_names, output_names\n"
    "  --set SECTION.KEY=VALUE\n"
    "                     override one model key after the file; repeatable, applied\n"
    "                     in order\n"
    "  -h, --help         show this help\n"
    "\n"
    "Files written in DIR (each appears only when complete; when one cannot be\n"
    "written, those of this run are removed again):\n"
    "  A.csv, B.csv, C.csv, D.csv\n"
    "                     the matrices (nx x nx, nx x 2, 3 x nx, 3 x 2): plain\n"
    "                     comma-separated numbers, no header, one matrix row per\n"
    "                     line, full double precision\n"
    "  plant.txt          the operating point, the names and units of the states,\n"
    "                     inputs and outputs, and how to load the matrices in\n"
    "                     Octave/MATLAB and python-control\n"
    "\n"
    "Exit status: 0 done; 1 failed (model, linearisation, output files); 2 bad\n"
    "command line.\n"
    "\n"
    "Examples:\n"
    "  rotbeam linearize --set model.type=simplified --set motion.speed=0.3 -o plant\n"
    "  rotbeam linearize kane.ini --set mesh.elements=10 -o kane-plant\n";

static int run(int argc, char **argv);

const cli_command cli_cmd_linearize = {
    "linearize", run, "open-loop state-space model (A, B, C, D) about the steady spin, CSV", usage};


typedef struct linearize_args {
    cmdline cmd; /* the model file and the --set list */
    const char *dir;
} linearize_args;



/* Splits the command line into linearize_args. Returns -1 to go on, else an exit status. */
static int parse(int argc, char **argv, linearize_args *a)
{
    const cmdline_option options[] = {
        {"-o", .value = &a->dir},
        {"--output", .value = &a->dir},
    };
    return cmdline_parse(&a->cmd, &cli_cmd_linearize, argc, argv, options, CMDLINE_COUNT(options));
}

/* Checks every option value. Returns -1 to go on, else an exit status. */
static int validate(const linearize_args *a)
{
    int rc = cmdline_check_sets(&a->cmd, "motion.speed=0.3");

    if (rc >= 0)
        return rc;
    if (!a->dir)
        return cli_usage_error("linearize", "the output directory is missing: give -o DIR");
    if (!*a->dir || strcmp(a->dir, "-") == 0)
        return cli_bad_value("linearize", "-o", a->dir, "expected a directory name");
    return -1;
}

/* ---- the description ------------------------------------------------------------------------ */

/* Units and meanings of the inputs and outputs, by the library's names. */
typedef struct signal_info {
    const char *name, *unit, *meaning;
} signal_info;

static const signal_info signals[] = {
    {"hub_torque", "N m", "torque applied to the hub"},
    {"piezo_moment", "N m", "piezo moment at the patch end x = l_p (its reaction at the root)"},
    {"tip_deflection", "m", "transverse tip deflection v(L)"},
    {"piezo_sensor", "rad", "piezo sensor signal theta(l_p) - theta(0) = theta(l_p)"},
    {"root_torque", "N m", "torque of the hub on the beam at the root, S0 R - M0 (shear S0, moment M0)"},
};

static const signal_info *signal_of(const char *name)
{
    for (size_t k = 0; name && k < sizeof signals / sizeof signals[0]; k++)
        if (strcmp(signals[k].name, name) == 0)
            return &signals[k];
    return NULL;
}

/* The unit of a state from its name: v_k, u_k [m]; theta_k, alpha, eta [rad]; d.../dt per s. */
static void state_unit(const char *name, char *buf, size_t n)
{
    int rate = strncmp(name, "d", 1) == 0 && strlen(name) > 4 &&
               strcmp(name + strlen(name) - 3, "/dt") == 0;
    const char *base = rate ? name + 1 : name, *unit = "";

    if (strncmp(base, "v_", 2) == 0 || strncmp(base, "u_", 2) == 0)
        unit = "m";
    else if (strncmp(base, "theta_", 6) == 0 || strncmp(base, "alpha", 5) == 0 ||
             strncmp(base, "eta", 3) == 0)
        unit = "rad";
    snprintf(buf, n, "%s%s", unit, rate && *unit ? "/s" : "");
}

static const char *profile_note(const rb_sim_options *o)
{
    switch (o->profile) {
    case RB_MOTION_SPINUP:
        return " (the final speed of the spin-up profile)";
    case RB_MOTION_TORQUE:
        return " (the initial speed of the torque profile)";
    default:
        return "";
    }
}

/* What the files hold. */
static void describe_files(FILE *out, int nx, int nu, int ny)
{
    fprintf(out,
            "rotbeam %s linearize: the open-loop plant, linearised about the steady spin\n"
            "\n"
            "    x' = A x + B u,   y = C x + D u\n"
            "\n"
            "Files (plain CSV: comma-separated numbers, no header, one matrix row per line,\n"
            "full double precision)\n"
            "  A.csv  %d x %d\n"
            "  B.csv  %d x %d\n"
            "  C.csv  %d x %d\n"
            "  D.csv  %d x %d\n"
            "\n",
            rb_version(), nx, nx, nx, nu, ny, nx, ny, nu);
}

/* The operating point and the physical system. */
static void describe_operating_point(FILE *out, const model_args *m)
{
    const rb_params *p = &m->params;
    const rb_sim_options *o = &m->options;

    fprintf(out, "Operating point\n");
    fprintf(out, "  hub speed   %g rad/s (motion.speed)%s, steady spin: straight beam%s\n",
            o->speed, profile_note(o), o->model == RB_MODEL_FULL ? ", steady axial stretch" : "");
    fprintf(out, "  hub         free: its torque is input 1; no controller (the ppf.* and mef.*\n"
                 "              gains are not applied)\n");
    fprintf(out, "  model       %s (model.type), %d elements (mesh.elements), a node at the\n"
                 "              piezo patch end l_p = %g m (ppf.patch_length)\n",
            model_args_type_name(o->model), p->elements, o->control.ppf_patch_length);
    if (p->sections.n > 0)
        fprintf(out,
                "  beam        L = %g m, properties from a table of %d stations (beam.properties),\n"
                "              I_b = %g kg m^2 with the tip body\n",
                p->beam.length, p->sections.n, rb_params_beam_inertia(p));
    else
        fprintf(out,
                "  beam        L = %g m, rho = %g kg/m^3, E = %g N/m^2, area %g m^2,\n"
                "              second moment %g m^4\n",
                p->beam.length, p->beam.density, p->beam.youngs_modulus, p->beam.area,
                p->beam.second_moment);
    if (p->tip.mass > 0 || p->tip.inertia > 0)
        fprintf(out, "  tip body    m = %g kg, J = %g kg m^2 (tip.mass, tip.inertia)\n", p->tip.mass,
                p->tip.inertia);
    fprintf(out, "  hub         I_h = %g kg m^2, R = %g m\n", p->hub.inertia, p->hub.radius);
    fprintf(out, "  damping     C = a M + b K with a = %g 1/s, b = %g s\n",
            p->damping_mass, p->damping_stiffness);
    fputc('\n', out);
}

/* The states, by index, name and unit. */
static void describe_states(FILE *out, const model_args *m, const rb_plant *pl, int nx)
{
    fprintf(out,
            "States x (nx = %d): the deviation from the steady spin, the generalized\n"
            "coordinates q, then their rates. v_k, theta_k: transverse deflection and slope at\n"
            "node k (node 0, the root, is clamped; node %d is the tip); u_k: axial\n"
            "displacement; alpha: hub angle; eta: PPF filter state (when present)\n",
            nx, m->params.elements);
    fprintf(out, "  %5s  %-16s %s\n", "index", "name", "unit");
    for (int i = 0; i < nx; i++) {
        const char *name = rb_plant_state_name(pl, i);
        char unit[16];
        state_unit(name ? name : "", unit, sizeof unit);
        fprintf(out, "  %5d  %-16s %s\n", i + 1, name ? name : "?", unit);
    }
    fputc('\n', out);
}

/* The inputs (part 0) or outputs (part 1), by index, name, unit and meaning. */
static void describe_signals(FILE *out, int part, int n)
{
    fprintf(out, "%s (%s = %d)\n", part == 0 ? "Inputs u" : "Outputs y",
            part == 0 ? "nu" : "ny", n);
    fprintf(out, "  %5s  %-16s %-5s %s\n", "index", "name", "unit", "meaning");
    for (int i = 0; i < n; i++) {
        const char *name = part == 0 ? rb_plant_input_name(i) : rb_plant_output_name(i);
        const signal_info *s = signal_of(name);
        fprintf(out, "  %5d  %-16s %-5s %s\n", i + 1, name ? name : "?", s ? s->unit : "",
                s ? s->meaning : "");
    }
    fputc('\n', out);
}

/* How to read the files into Octave/MATLAB and Python. */
static void describe_use(FILE *out)
{
    fprintf(out, "Indices count from 1 (Octave/MATLAB rows and columns); in Python subtract 1.\n"
                 "\n"
                 "Octave / MATLAB (run in this directory)\n"
                 "  A = csvread('A.csv'); B = csvread('B.csv');\n"
                 "  C = csvread('C.csv'); D = csvread('D.csv');\n"
                 "  %% or A = dlmread('A.csv', ','); in MATLAB also A = readmatrix('A.csv')\n"
                 "  sys = ss(A, B, C, D);   %% Octave: pkg load control first\n"
                 "\n"
                 "Python (numpy, python-control; run in this directory)\n"
                 "  import numpy, control\n"
                 "  A, B, C, D = (numpy.loadtxt(f + '.csv', delimiter=',', ndmin=2) for f in 'ABCD')\n"
                 "  sys = control.ss(A, B, C, D)\n");
}

static void write_description(FILE *out, const model_args *m, const rb_plant *pl)
{
    int nx, nu, ny;

    rb_plant_size(pl, &nx, &nu, &ny);
    describe_files(out, nx, nu, ny);
    describe_operating_point(out, m);
    describe_states(out, m, pl, nx);
    describe_signals(out, 0, nu);
    describe_signals(out, 1, ny);
    describe_use(out);
}

/* The model, the outputs (the directory made, every file checked before the work), the plant,
   the commit: the files appear all together or none. */
static int linearize(const linearize_args *a)
{
    rb_plant *pl = NULL;
    rb_error err = {RB_OK, ""};
    rb_status st;
    plant_out po;
    int rc;
    job j;

    if ((rc = job_start(&j, "linearize", &a->cmd, 1)) < 0 &&
        (rc = plant_out_open(&po, &j, "-o", a->dir, "plant.txt")) < 0) {
        if ((st = rb_plant_create(&j.m.params, &j.m.options, &pl, &err)) != RB_OK)
            rc = cli_fail_lib(st, &err);
        else if ((rc = plant_out_write(&po, pl)) == 0) {
            if (!po.mat)
                write_description(atomic_file_stream(po.file[4]), &j.m, pl);
            rc = job_commit(&j);
        }
    }
    rb_plant_destroy(pl);
    return job_end(&j, rc);
}

static void release(linearize_args *a) { cmdline_free(&a->cmd); }

CMDLINE_RUN_STEPS(linearize_args, cmdline_no_init, parse, validate, linearize, release)
