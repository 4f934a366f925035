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

/* ---- where values live --------------------------------------------------------------------- */

/** Everything a model file can set. The plain parameters plus the model-only keys. */
typedef struct rb_model_values {
    rb_params params;
    double width;  /* b [m], beam.width */
    double height; /* h [m], beam.height */
} rb_model_values;

/* ---- key types and ranges ------------------------------------------------------------------ */

typedef enum rb_key_type {
    RB_KEY_DOUBLE, /* stored as double */
    RB_KEY_INT     /* stored as int; written as a decimal integer */
    /* later: RB_KEY_STRING, RB_KEY_ENUM */
} rb_key_type;

/** An interval of accepted values and its text (the text is built from the same tokens). */
typedef struct rb_key_range {
    double min, max;
    bool min_inclusive, max_inclusive;
    const char *text;
} rb_key_range;

// clang-format off
/* Range constructors: the numbers and the text come from the same macro arguments. */
#define RB_GT(a)        {(a), INFINITY, false, false, "> " #a}
#define RB_GE(a)        {(a), INFINITY, true, false, ">= " #a}
#define RB_IN(a, b)     {(a), (b), true, true, #a " .. " #b}
#define RB_INT_IN(a, b) {(a), (b), true, true, "integer " #a " .. " #b}

/*
 * The key table. One entry per key:
 *   X(ID, section, key, TYPE, range, unit, default, field in rb_model_values, doc)
 * Section and key names are lower case; keys of one section stay together; the order here is
 * the order of the documentation. Units: "-" for dimensionless.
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
    X(HUB_INERTIA, "hub", "inertia", DOUBLE, RB_GE(0), "kg m^2", RB_T1_HUB_INERTIA, \
      params.hub.inertia, "hub moment of inertia I_h about its axis") \
    X(HUB_RADIUS, "hub", "radius", DOUBLE, RB_GE(0), "m", RB_T1_HUB_RADIUS, \
      params.hub.radius, "hub radius R: the beam root is clamped at distance R from the axis") \
    X(MESH_ELEMENTS, "mesh", "elements", INT, RB_INT_IN(1, 100000), "-", RB_T1_ELEMENTS, \
      params.elements, "number of equal beam finite elements")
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

/** Reads/writes the key's value in `values` (ints are converted to/from double exactly). */
double rb_key_value(const rb_key_def *k, const rb_model_values *values);
void rb_key_store(const rb_key_def *k, rb_model_values *values, double v);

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
