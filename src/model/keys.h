/*
 * keys.h — the one table of model keys (private to the library and its tests).
 *
 * RB_KEY_LIST below drives everything about a key: parsing (type), validation (range),
 * the range text of error messages and of rb_model_key_info, the unit, the one-line doc,
 * the default and where the value lives in rb_model_values. Adding a key is one entry here
 * (plus the field it stores into, when that field does not exist yet).
 */
#ifndef RB_MODEL_KEYS_H
#define RB_MODEL_KEYS_H

#include <math.h>
#include <stdbool.h>
#include <stddef.h>

#include "rotbeam.h"

/* ---- the paper's Table 1 (with the errata of NOTES.md) ----------------------------------- */

#define RB_T1_DENSITY 2700.0   /* rho [kg/m^3], aluminium */
#define RB_T1_MODULUS 71e9     /* E [N/m^2] */
#define RB_T1_WIDTH 1e-3       /* b [m]: in the plane of rotation, the bending thickness */
#define RB_T1_HEIGHT 0.10      /* h [m]: along the hub axis */
#define RB_T1_LENGTH 1.10      /* L [m] */
#define RB_T1_HUB_INERTIA 3.84 /* I_h [kg m^2] (printed "kg/m^2" in the paper) */
#define RB_T1_HUB_RADIUS 0.1   /* R [m] */
#define RB_T1_ELEMENTS 20

/* A rectangular section of width w (in the plane of rotation) and height h (along the hub
 * axis), bending in the plane of rotation. The same expressions serve the compile-time
 * defaults and the run-time width/height rule, so both round identically. */
#define RB_RECT_AREA(w, h) ((w) * (h))
#define RB_RECT_SECOND_MOMENT(w, h) ((h) * (w) * (w) * (w) / 12.0)

#define RB_T1_AREA RB_RECT_AREA(RB_T1_WIDTH, RB_T1_HEIGHT)
#define RB_T1_SECOND_MOMENT RB_RECT_SECOND_MOMENT(RB_T1_WIDTH, RB_T1_HEIGHT)

/* ---- time-domain defaults: RB_DEFAULT_* of rotbeam.h ------------------------------------- */

/* ---- where values live --------------------------------------------------------------------- */

/** A torque table read from motion.torque_file (owned by the rb_model; see torque_table.h). */
typedef struct rb_torque_table rb_torque_table;
/** A property table read from beam.properties (owned by the rb_model; see section_table.h). */
typedef struct rb_section_file rb_section_file;

/** Everything a model file can set. The plain parameters plus the model-only keys. */
typedef struct rb_model_values {
    rb_params params;
    double width;  /* b [m], beam.width */
    double height; /* h [m], beam.height */
    /* Everything below is outside rb_params (so rb_params_check does not look at it). */
    int model_type;                         /* model.type: an rb_dyn_model */
    int profile;                            /* motion.profile: an rb_motion_profile */
    double speed, spinup_time, torque;      /* motion.* */
    rb_torque_table *torque_table;          /* motion.torque_file: NULL = none */
    rb_section_file *section_file;          /* beam.properties: NULL = none (uniform beam) */
    double tip_deflection;                  /* initial.tip_deflection */
    double rtol, atol;                      /* solver.* */
    int max_steps;
    int method;                             /* solver.method: an rb_solver_method */
    double duration, step;                  /* output.* */
    int ppf_enabled;                        /* ppf.*: enabled is 0 or 1 */
    double ppf_gain, ppf_damping, ppf_frequency;
    double ppf_patch_length;                /* NaN unless set: beam.length / 10 then */
    int mef_enabled;                        /* mef.* */
    double mef_g1, mef_g2, mef_g3;
    double sample_time, delay;              /* control.* */
} rb_model_values;

/* ---- key types and ranges ------------------------------------------------------------------ */

typedef enum rb_key_type {
    RB_KEY_DOUBLE, /* stored as double; "real" */
    RB_KEY_INT,    /* stored as int; written as a decimal integer; "integer" */
    RB_KEY_BOOL,   /* stored as int 0/1; written true|false|yes|no|on|off|1|0; "boolean" */
    RB_KEY_CHOICE, /* stored as int: the index of the word (the enum value); "choice" */
    RB_KEY_PATH    /* a file name, read when the key is set: motion.torque_file, whose field
                      is an rb_torque_table *, and beam.properties, an rb_section_file *, both
                      owned by the rb_model; "path" */
} rb_key_type;

#define RB_KEY_WORDS_MAX 8

/**
 * An interval of accepted values and its text (the text is built from the same tokens).
 * Booleans and choices are stored as integers in min .. max and also list their words: a
 * choice's value is the index of its word; a boolean's words alternate true, false.
 */
typedef struct rb_key_range {
    double min, max;
    bool min_inclusive, max_inclusive;
    const char *text;  /* the "accepted" text of messages, without the unit */
    const char *words; /* choices: "full|simplified|linear"; NULL for the other types */
    const char *word[RB_KEY_WORDS_MAX + 1]; /* booleans and choices: the words, NULL-ended */
} rb_key_range;

// clang-format off
/* Range constructors: the numbers and the text come from the same macro arguments. */
#define RB_GT(a)        {(a), INFINITY, false, false, "> " #a, NULL, {NULL}}
#define RB_GE(a)        {(a), INFINITY, true, false, ">= " #a, NULL, {NULL}}
#define RB_IN(a, b)     {(a), (b), true, true, #a " .. " #b, NULL, {NULL}}
#define RB_OPEN(a, b)   {(a), (b), false, false, "> " #a " and < " #b, NULL, {NULL}}
#define RB_FINITE       {-INFINITY, INFINITY, false, false, "finite", NULL, {NULL}}
#define RB_INT_IN(a, b) {(a), (b), true, true, "integer " #a " .. " #b, NULL, {NULL}}
#define RB_BOOLEAN      {0, 1, true, true, "true, false, yes, no, on, off, 1, 0", NULL, \
                         {"true", "false", "yes", "no", "on", "off", "1", "0", NULL}}
#define RB_CHOICE2(a, b) {0, 1, true, true, a ", " b, a "|" b, {a, b, NULL}}
#define RB_CHOICE3(a, b, c) {0, 2, true, true, a ", " b ", " c, a "|" b "|" c, {a, b, c, NULL}}
#define RB_CSV_FILE     {0, 0, true, true, "CSV file (time,torque)", NULL, {NULL}}
#define RB_CSV_SECTIONS {0, 0, true, true, "CSV file with a header: station,mass_per_length," \
                         "ei_inplane,ei_flapwise,ea[,rotary_inertia]", NULL, {NULL}}

/*
 * The key table. One entry per key:
 *   X(ID, section, key, TYPE, range, unit, default, field in rb_model_values, doc)
 * Section and key names are lower case; keys of one section stay together; the order here is
 * the order of the documentation. Units: "-" for dimensionless. The default of a choice is the
 * index of its word, of a boolean 0 or 1; NAN when there is no fixed default (a path, or a
 * value derived from other keys at resolution, as ppf.patch_length).
 */
#define RB_KEY_LIST(X) \
    X(BEAM_DENSITY, "beam", "density", DOUBLE, RB_GT(0), "kg/m^3", RB_T1_DENSITY, \
      params.beam.density, "mass density rho") \
    X(BEAM_YOUNGS_MODULUS, "beam", "youngs_modulus", DOUBLE, RB_GT(0), "N/m^2", RB_T1_MODULUS, \
      params.beam.youngs_modulus, "Young's modulus E") \
    X(BEAM_AREA, "beam", "area", DOUBLE, RB_GT(0), "m^2", RB_T1_AREA, \
      params.beam.area, "cross-section area A (not together with width/height)") \
    X(BEAM_SECOND_MOMENT, "beam", "second_moment", DOUBLE, RB_GT(0), "m^4", RB_T1_SECOND_MOMENT, \
      params.beam.second_moment, \
      "second moment of area I for bending in the plane of rotation (not together with width/height)") \
    X(BEAM_LENGTH, "beam", "length", DOUBLE, RB_GT(0), "m", RB_T1_LENGTH, \
      params.beam.length, "beam length L from the hub surface to the tip") \
    X(BEAM_WIDTH, "beam", "width", DOUBLE, RB_GT(0), "m", RB_T1_WIDTH, \
      width, "section side b in the plane of rotation (bending thickness); gives A = b h, I = h b^3/12") \
    X(BEAM_HEIGHT, "beam", "height", DOUBLE, RB_GT(0), "m", RB_T1_HEIGHT, \
      height, "section side h along the hub axis; gives A = b h, I = h b^3/12") \
    X(BEAM_PROPERTIES, "beam", "properties", PATH, RB_CSV_SECTIONS, "m, kg/m, N m^2, N m^2, N, kg m", \
      NAN, section_file, \
      "spanwise section properties, interpolated linearly between stations from 0 to beam.length " \
      "(default: none, a uniform beam; not together with density, youngs_modulus, area, " \
      "second_moment, width, height)") \
    X(BEAM_DAMPING_MASS, "beam", "damping_mass", DOUBLE, RB_GE(0), "1/s", 0.0, \
      params.damping_mass, "Rayleigh damping C = a M + b K of the beam: the mass factor a") \
    X(BEAM_DAMPING_STIFFNESS, "beam", "damping_stiffness", DOUBLE, RB_GE(0), "s", 0.0, \
      params.damping_stiffness, "Rayleigh damping C = a M + b K of the beam: the stiffness factor b") \
    X(HUB_INERTIA, "hub", "inertia", DOUBLE, RB_GE(0), "kg m^2", RB_T1_HUB_INERTIA, \
      params.hub.inertia, "hub moment of inertia I_h about its axis") \
    X(HUB_RADIUS, "hub", "radius", DOUBLE, RB_GE(0), "m", RB_T1_HUB_RADIUS, \
      params.hub.radius, "hub radius R: the beam root is clamped at distance R from the axis") \
    X(MESH_ELEMENTS, "mesh", "elements", INT, RB_INT_IN(1, 100000), "-", RB_T1_ELEMENTS, \
      params.elements, "number of equal beam finite elements") \
    X(MESH_AT_STATIONS, "mesh", "at_stations", BOOL, RB_BOOLEAN, "-", 0, params.mesh_at_stations, \
      "a node at every station of beam.properties (the elements shared among the intervals by length)") \
    X(TIP_MASS, "tip", "mass", DOUBLE, RB_GE(0), "kg", 0.0, params.tip.mass, \
      "point mass at the beam tip") \
    X(TIP_INERTIA, "tip", "inertia", DOUBLE, RB_GE(0), "kg m^2", 0.0, params.tip.inertia, \
      "moment of inertia of the tip body about the axis through the tip parallel to the hub axis") \
    X(MODEL_TYPE, "model", "type", CHOICE, RB_CHOICE3("full", "simplified", "linear"), "-", \
      RB_MODEL_FULL, model_type, \
      "time-domain model: full (axial + transverse + hub), simplified (transverse + hub), " \
      "linear (simplified without centrifugal stiffening)") \
    X(MOTION_PROFILE, "motion", "profile", CHOICE, RB_CHOICE3("constant", "spinup", "torque"), \
      "-", RB_MOTION_CONSTANT, profile, \
      "hub motion: constant speed, smooth spin-up to the speed (both prescribed), or a free hub " \
      "driven by a torque") \
    X(MOTION_SPEED, "motion", "speed", DOUBLE, RB_FINITE, "rad/s", RB_DEFAULT_SPEED, speed, \
      "hub speed: the constant speed, the final speed of the spin-up, the initial speed (torque)") \
    X(MOTION_SPINUP_TIME, "motion", "spinup_time", DOUBLE, RB_GT(0), "s", RB_DEFAULT_SPINUP_TIME, \
      spinup_time, "duration T of the spin-up from rest to motion.speed") \
    X(MOTION_TORQUE, "motion", "torque", DOUBLE, RB_FINITE, "N m", 0.0, torque, \
      "constant hub torque of the torque profile (unused when motion.torque_file is given)") \
    X(MOTION_TORQUE_FILE, "motion", "torque_file", PATH, RB_CSV_FILE, "s, N m", NAN, \
      torque_table, \
      "hub torque table of the torque profile, interpolated linearly (default: none, use " \
      "motion.torque)") \
    X(INITIAL_TIP_DEFLECTION, "initial", "tip_deflection", DOUBLE, RB_FINITE, "m", 0.0, \
      tip_deflection, "initial static deflection of the tip (a pluck), released at t = 0") \
    X(SOLVER_RTOL, "solver", "rtol", DOUBLE, RB_OPEN(0, 1), "-", RB_DEFAULT_RTOL, rtol, \
      "relative tolerance of the integrator") \
    X(SOLVER_ATOL, "solver", "atol", DOUBLE, RB_GT(0), "-", RB_DEFAULT_ATOL, atol, \
      "absolute tolerance of the integrator on the coordinates (m, rad); it bounds the " \
      "accuracy: lower it with rtol") \
    X(SOLVER_MAX_STEPS, "solver", "max_steps", INT, RB_INT_IN(1, 1000000000), "-", \
      RB_DEFAULT_MAX_STEPS, max_steps, \
      "limit on the integrator steps to reach the next output time (or controller event)") \
    X(SOLVER_METHOD, "solver", "method", CHOICE, RB_CHOICE2("radau", "bdf"), "-", RB_METHOD_RADAU, \
      method, \
      "time integrator: radau (3-stage Radau IIA, order 5, L-stable) or bdf (SUNDIALS IDA, BDF " \
      "order <= 2)") \
    X(OUTPUT_DURATION, "output", "duration", DOUBLE, RB_GT(0), "s", RB_DEFAULT_DURATION, duration, \
      "simulated time: the run goes from t = 0 to this end time") \
    X(OUTPUT_STEP, "output", "step", DOUBLE, RB_GT(0), "s", RB_DEFAULT_STEP, step, \
      "interval of the output rows (at most output.duration)") \
    X(PPF_ENABLED, "ppf", "enabled", BOOL, RB_BOOLEAN, "-", 0, ppf_enabled, \
      "positive position feedback through a piezo patch pair at the beam root") \
    X(PPF_GAIN, "ppf", "gain", DOUBLE, RB_GE(0), "-", RB_DEFAULT_PPF_GAIN, ppf_gain, \
      "dimensionless PPF gain g (stable for g < 1 at rest)") \
    X(PPF_DAMPING, "ppf", "damping", DOUBLE, RB_GE(0), "-", RB_DEFAULT_PPF_DAMPING, ppf_damping, \
      "damping ratio xi_f of the PPF filter") \
    X(PPF_FREQUENCY, "ppf", "frequency", DOUBLE, RB_GT(0), "rad/s", RB_DEFAULT_PPF_FREQUENCY, \
      ppf_frequency, "frequency omega_f of the PPF filter") \
    X(PPF_PATCH_LENGTH, "ppf", "patch_length", DOUBLE, RB_GT(0), "m", NAN, ppf_patch_length, \
      "length l_p of the piezo patch from the root, below beam.length " \
      "(default: beam.length / 10)") \
    X(MEF_ENABLED, "mef", "enabled", BOOL, RB_BOOLEAN, "-", 0, mef_enabled, \
      "momentum exchange feedback through the hub motor (the hub becomes free)") \
    X(MEF_G1, "mef", "g1", DOUBLE, RB_FINITE, "N m/rad", 0.0, mef_g1, \
      "MEF gain g1 on the hub angle error") \
    X(MEF_G2, "mef", "g2", DOUBLE, RB_FINITE, "N m s/rad", 0.0, mef_g2, \
      "MEF gain g2 on the hub speed error") \
    X(MEF_G3, "mef", "g3", DOUBLE, RB_FINITE, "-", 0.0, mef_g3, \
      "MEF gain g3 on the root torque of the beam") \
    X(CONTROL_SAMPLE_TIME, "control", "sample_time", DOUBLE, RB_GE(0), "s", 0.0, sample_time, \
      "sampling interval of a digital controller (zero-order hold); 0: ideal continuous") \
    X(CONTROL_DELAY, "control", "delay", DOUBLE, RB_GE(0), "s", 0.0, delay, \
      "measurement-to-actuation delay of the digital controller (needs control.sample_time > 0)")
// clang-format on

typedef enum rb_key_id {
#define RB_KEY_ID_(id, ...) RB_KEY_##id,
    RB_KEY_LIST(RB_KEY_ID_)
#undef RB_KEY_ID_
        RB_KEY_COUNT
} rb_key_id;

/** One row of the key table. */
typedef struct rb_key_def {
    const char *section;
    const char *key;
    rb_key_type type;
    rb_key_range range;
    const char *unit; /* "-" for dimensionless */
    double default_value;
    size_t offset;  /* of the value in rb_model_values */
    bool in_params; /* the value is part of rb_params (checked by rb_params_check) */
    const char *doc;
} rb_key_def;

/** Row `id` of the table (id in 0..RB_KEY_COUNT-1). */
const rb_key_def *rb_key_get(rb_key_id id);
/** The row of section.key, or NULL. */
const rb_key_def *rb_key_find(const char *section, const char *key);
/** Whether any key lives in this section. */
bool rb_key_section_known(const char *section);
/** Index of the row (its rb_key_id). */
rb_key_id rb_key_index(const rb_key_def *k);

/** Whether v lies in the key's range (false for NaN; infinities only if the range says so). */
bool rb_key_in_range(const rb_key_def *k, double v);
/** Writes the "accepted" text of error messages: "> 0 (m)", "integer 1 .. 100000". */
void rb_key_accepted(const rb_key_def *k, char *buf, size_t size);

/** Reads/writes the key's value in `values` (ints, booleans and choices are converted to/from
 * double exactly; a path key has no number: NAN, and storing is a no-op). */
double rb_key_value(const rb_key_def *k, const rb_model_values *values);
void rb_key_store(const rb_key_def *k, rb_model_values *values, double v);

/** "real", "integer", "boolean", "choice" or "path". */
const char *rb_key_type_name(rb_key_type type);

/** Index of the word w[0..n-1] among the words of a boolean or choice key, or -1. */
int rb_key_word_index(const rb_key_def *k, const char *w, size_t n);
/** The value the word of index i stands for: i for a choice, 1 or 0 for a boolean. */
double rb_key_word_value(const rb_key_def *k, int i);
/** The word that writes value v ("full", "false"); NULL for other types or no such value. */
const char *rb_key_word_of(const rb_key_def *k, double v);
/**
 * Writes " (did you mean full?)" when w[0..n-1] is close to one word of the key (the same rule
 * as for key names, ignoring case), else "" (buf always NUL-terminated).
 */
void rb_key_suggest_word(const rb_key_def *k, const char *w, size_t n, char *buf, size_t size);

/** values = every key at its default. */
void rb_key_defaults(rb_model_values *values);

/**
 * Writes a short hint for an unknown section/key: " (did you mean beam.density?)" when one
 * known key is close, else "" (buf always NUL-terminated).
 */
void rb_key_suggest(const char *section, const char *key, char *buf, size_t size);
/** Same for an unknown section header: " (did you mean [beam]?)" or "". */
void rb_key_suggest_section(const char *section, char *buf, size_t size);
/** Writes the comma-separated names of the known sections ("beam, hub, mesh"). */
void rb_key_list_sections(char *buf, size_t size);
/** Writes the comma-separated keys of one section ("density, youngs_modulus, ..."). */
void rb_key_list_section(const char *section, char *buf, size_t size);

#endif
