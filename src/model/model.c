/*
 * The model: key values (Table 1 defaults), INI model files and "section.key=value" overrides.
 *
 * File syntax (parsed with inih, driven by a reader of our own that keeps inih's Debian build
 * from silently continuing indented lines, cutting long lines or skipping empty unknown
 * sections; see "model files" below):
 *   - "[section]" headers, "key = value" lines, blank lines;
 *   - comment lines start with ';' or '#'; a value may be followed by "; comment" or
 *     " # comment" (a '#' after a blank; "a#b" stays a value);
 *   - leading/trailing whitespace and indentation are ignored, there are no continuation lines;
 *   - names are case-sensitive lower case, every key must be under a known section header;
 *   - a line holds at most RB_MODEL_LINE_MAX characters (without the line end);
 *   - a key may appear only once per file (a duplicate is an error: it is almost always a
 *     forgotten earlier line); across files and --set assignments the later one wins.
 * A failed read or set leaves the model as it was.
 *
 * Value types (keys.h): numbers (real, integer), booleans and choices (words), and the path of
 * motion.torque_file, whose CSV table is read when the key is set and then owned by the model
 * (relative paths are taken from the directory of the model file that names them; for --set
 * and rb_model_set_key from the current directory).
 */
#include <errno.h>
#include <ini.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "core/line_reader.h"
#include "fe/sections.h"
#include "model/keys.h"
#include "model/section_table.h"
#include "model/torque_table.h"
#include "rotbeam.h"

#define RB_MODEL_LINE_MAX 200
/* A model file is a few hundred lines; anything far larger is not one (and would only fill the
 * memory): refused with the limit. */
#define RB_MODEL_FILE_MAX_BYTES (4LL << 20)
#define RB_WHERE_SIZE 256

struct rb_model {
    rb_model_values values;
    bool set[RB_KEY_COUNT];                  /* explicitly assigned (not the default) */
    char where[RB_KEY_COUNT][RB_WHERE_SIZE]; /* "model.ini:3" of the last assignment */
};

/* ---- small string helpers ---------------------------------------------------------------- */

static bool is_space(char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

static const char *skip_space(const char *s)
{
    while (is_space(*s))
        s++;
    return s;
}

/* Trims s in place (leading and trailing whitespace) and returns the trimmed start. */
static char *trim(char *s)
{
    s = (char *)skip_space(s);
    size_t n = strlen(s);
    while (n > 0 && is_space(s[n - 1]))
        s[--n] = '\0';
    return s;
}

/* Length of s without trailing whitespace. */
static int trimmed_length(const char *s)
{
    size_t n = strlen(s);
    while (n > 0 && is_space(s[n - 1]))
        n--;
    return n > INT_MAX ? INT_MAX : (int)n;
}

/* Keeps err->message on one line whatever the caller's strings hold; returns s. */
static rb_status one_line(rb_error *err, rb_status s)
{
    if (err && s != RB_OK) {
        for (char *c = err->message; *c; c++) {
            if ((unsigned char)*c < 0x20 || *c == 0x7f)
                *c = ' ';
        }
    }
    return s;
}

/* "origin:line: " (line > 0), "origin: " or "" (no origin). */
static void format_prefix(char *buf, size_t size, const char *origin, int line)
{
    if (!origin || !origin[0]) {
        if (line > 0)
            snprintf(buf, size, "line %d: ", line);
        else if (size > 0)
            buf[0] = '\0';
        return;
    }
    if (line > 0)
        snprintf(buf, size, "%s:%d: ", origin, line);
    else
        snprintf(buf, size, "%s: ", origin);
}

/* "origin:line" or "origin", as recorded for conflict messages. */
static void format_where(char *buf, size_t size, const char *origin, int line)
{
    const char *o = origin && origin[0] ? origin : "(unknown origin)";
    if (line > 0)
        snprintf(buf, size, "%s:%d", o, line);
    else
        snprintf(buf, size, "%s", o);
}

/* ---- create / destroy --------------------------------------------------------------------- */

rb_status rb_model_create(rb_model **out, rb_error *err)
{
    if (!out)
        return rb_error_set(err, RB_ERR_INVALID, "rb_model_create: out is NULL");
    *out = NULL;
    rb_model *m = calloc(1, sizeof *m);
    if (!m)
        return rb_error_set(err, RB_ERR_NOMEM, "rb_model_create: out of memory");
    rb_key_defaults(&m->values);
    *out = m;
    rb_error_clear(err);
    return RB_OK;
}

void rb_model_destroy(rb_model *m)
{
    if (!m)
        return;
    rb_torque_table_destroy(m->values.torque_table);
    rb_section_file_destroy(m->values.section_file);
    free(m);
}

/* ---- value parsing ------------------------------------------------------------------------- */

typedef enum value_problem {
    VALUE_OK,
    VALUE_MISSING,
    VALUE_NOT_NUMBER,
    VALUE_NOT_INTEGER,
    VALUE_NOT_FINITE,
    VALUE_UNREPRESENTABLE, /* strtod/strtol ERANGE */
    VALUE_OUT_OF_RANGE,
    VALUE_UNKNOWN_WORD, /* a choice */
    VALUE_NOT_BOOLEAN,
    VALUE_HEX /* strtod reads "0x1p3": refused, the keys take decimal numbers */
} value_problem;

static const char *problem_text(value_problem p)
{
    switch (p) {
    case VALUE_OK:
        return "ok";
    case VALUE_MISSING:
        return "missing value";
    case VALUE_NOT_NUMBER:
        return "not a number";
    case VALUE_NOT_INTEGER:
        return "not an integer";
    case VALUE_NOT_FINITE:
        return "not a finite number";
    case VALUE_UNREPRESENTABLE:
        return "out of range (not representable as a double)";
    case VALUE_OUT_OF_RANGE:
        return "out of range";
    case VALUE_UNKNOWN_WORD:
        return "unknown value";
    case VALUE_NOT_BOOLEAN:
        return "not a boolean";
    case VALUE_HEX:
        return "a hexadecimal number (write it in decimal)";
    }
    return "invalid value";
}

static rb_status problem_status(value_problem p)
{
    switch (p) {
    case VALUE_MISSING:
    case VALUE_NOT_NUMBER:
    case VALUE_NOT_INTEGER:
    case VALUE_UNKNOWN_WORD:
    case VALUE_NOT_BOOLEAN:
    case VALUE_HEX:
        return RB_ERR_INVALID;
    default:
        return RB_ERR_RANGE;
    }
}

/* Whole-text decimal integer (trailing whitespace allowed). */
static value_problem parse_int(const char *s, double *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (end == s || *skip_space(end) != '\0') {
        (void)strtod(s, &end); /* "2.5" is a number, just not an integer */
        bool is_number = end != s && *skip_space(end) == '\0';
        return is_number ? VALUE_NOT_INTEGER : VALUE_NOT_NUMBER;
    }
    if (errno == ERANGE)
        return VALUE_UNREPRESENTABLE;
    *out = (double)v;
    return VALUE_OK;
}

/* Whole-text floating-point number (trailing whitespace allowed). */
static value_problem parse_double(const char *s, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *skip_space(end) != '\0')
        return VALUE_NOT_NUMBER;
    if (errno == ERANGE)
        return VALUE_UNREPRESENTABLE; /* overflow, or underflow to zero or a subnormal */
    if (!isfinite(v))
        return VALUE_NOT_FINITE; /* "inf", "nan" written out */
    *out = v + 0.0;              /* -0 becomes +0 */
    return VALUE_OK;
}

/* A boolean or a choice: one of the key's words (case-sensitive, trailing whitespace allowed). */
static value_problem parse_word(const rb_key_def *k, const char *s, double *out)
{
    int i = rb_key_word_index(k, s, (size_t)trimmed_length(s));
    if (i < 0)
        return k->type == RB_KEY_BOOL ? VALUE_NOT_BOOLEAN : VALUE_UNKNOWN_WORD;
    *out = rb_key_word_value(k, i);
    return VALUE_OK;
}

/* Parses text (leading whitespace already skipped) as a value of key k and range-checks it.
 * Not for paths. */
static value_problem parse_value(const rb_key_def *k, const char *text, double *out)
{
    if (*text == '\0')
        return VALUE_MISSING;
    if (k->type == RB_KEY_BOOL || k->type == RB_KEY_CHOICE)
        return parse_word(k, text, out);
    double v = 0.0;
    const char *h = text + (*text == '+' || *text == '-');
    if (h[0] == '0' && (h[1] == 'x' || h[1] == 'X'))
        return VALUE_HEX; /* strtod would read it as hexadecimal */
    value_problem p = k->type == RB_KEY_INT ? parse_int(text, &v) : parse_double(text, &v);
    if (p != VALUE_OK)
        return p;
    if (!rb_key_in_range(k, v))
        return VALUE_OUT_OF_RANGE;
    *out = v;
    return VALUE_OK;
}

static rb_status value_error(rb_error *err, const char *prefix, const rb_key_def *k,
                             const char *text, value_problem p)
{
    char accepted[128];
    rb_key_accepted(k, accepted, sizeof accepted);
    if (p == VALUE_MISSING)
        return rb_error_set(err, problem_status(p), "%s%s.%s: missing value, accepted: %s", prefix,
                            k->section, k->key, accepted);
    char hint[160] = "";
    if (p == VALUE_UNKNOWN_WORD || p == VALUE_NOT_BOOLEAN)
        rb_key_suggest_word(k, text, (size_t)trimmed_length(text), hint, sizeof hint);
    return rb_error_set(err, problem_status(p), "%s%s.%s = %.*s: %s%s, accepted: %s", prefix,
                        k->section, k->key, trimmed_length(text), text, problem_text(p), hint,
                        accepted);
}

/* ---- width/height versus area/second_moment ----------------------------------------------- */

static bool is_section_size(rb_key_id id)
{
    return id == RB_KEY_BEAM_AREA || id == RB_KEY_BEAM_SECOND_MOMENT;
}
static bool is_section_side(rb_key_id id)
{
    return id == RB_KEY_BEAM_WIDTH || id == RB_KEY_BEAM_HEIGHT;
}

/* The uniform section keys, which a property table replaces. */
static const rb_key_id uniform_keys[] = {RB_KEY_BEAM_DENSITY, RB_KEY_BEAM_YOUNGS_MODULUS, RB_KEY_BEAM_AREA,
                                         RB_KEY_BEAM_SECOND_MOMENT, RB_KEY_BEAM_WIDTH, RB_KEY_BEAM_HEIGHT};
#define N_UNIFORM_KEYS (int)(sizeof uniform_keys / sizeof uniform_keys[0])

static bool is_uniform_key(rb_key_id id)
{
    for (int i = 0; i < N_UNIFORM_KEYS; i++)
        if (uniform_keys[i] == id)
            return true;
    return false;
}

/* The explicitly set key that excludes `id`, or RB_KEY_COUNT when there is none. */
static rb_key_id conflicting_key(const rb_model *m, rb_key_id id)
{
    static const rb_key_id sizes[] = {RB_KEY_BEAM_AREA, RB_KEY_BEAM_SECOND_MOMENT};
    static const rb_key_id sides[] = {RB_KEY_BEAM_WIDTH, RB_KEY_BEAM_HEIGHT};
    if (id == RB_KEY_BEAM_PROPERTIES) {
        for (int i = 0; i < N_UNIFORM_KEYS; i++)
            if (m->set[uniform_keys[i]])
                return uniform_keys[i];
    }
    if (is_uniform_key(id) && m->set[RB_KEY_BEAM_PROPERTIES] && m->values.section_file)
        return RB_KEY_BEAM_PROPERTIES;
    const rb_key_id *other = is_section_size(id) ? sides : is_section_side(id) ? sizes : NULL;
    for (int i = 0; other && i < 2; i++) {
        if (m->set[other[i]])
            return other[i];
    }
    return RB_KEY_COUNT;
}

static rb_status conflict_error(rb_error *err, const char *prefix, const rb_model *m,
                                const rb_key_def *k, const char *text, rb_key_id other)
{
    const rb_key_def *o = rb_key_get(other);
    if (other == RB_KEY_BEAM_PROPERTIES || rb_key_index(k) == RB_KEY_BEAM_PROPERTIES)
        return rb_error_set(err, RB_ERR_INVALID,
                            "%s%s.%s = %.*s: conflicts with %s.%s set at %s; give either beam.properties "
                            "(a table) or the uniform section keys beam.density, youngs_modulus, area, "
                            "second_moment, width, height",
                            prefix, k->section, k->key, trimmed_length(text), text, o->section, o->key,
                            m->where[other]);
    return rb_error_set(err, RB_ERR_INVALID,
                        "%s%s.%s = %.*s: conflicts with %s.%s set at %s; give either beam.area and "
                        "beam.second_moment, or beam.width and beam.height",
                        prefix, k->section, k->key, trimmed_length(text), text, o->section, o->key,
                        m->where[other]);
}

/* ---- assignment ---------------------------------------------------------------------------- */

static rb_status unknown_key_error(rb_error *err, const char *prefix, const char *section,
                                   const char *key)
{
    char hint[160], list[256];
    rb_key_suggest(section, key, hint, sizeof hint);
    if (!rb_key_section_known(section)) {
        if (!hint[0])
            rb_key_suggest_section(section, hint, sizeof hint);
        rb_key_list_sections(list, sizeof list);
        return rb_error_set(err, RB_ERR_UNKNOWN_KEY,
                            "%sunknown section [%s] of key %s.%s%s; known sections: %s", prefix,
                            section, section, key, hint, list);
    }
    if (hint[0])
        return rb_error_set(err, RB_ERR_UNKNOWN_KEY, "%sunknown key %s.%s%s", prefix, section, key,
                            hint);
    rb_key_list_section(section, list, sizeof list);
    return rb_error_set(err, RB_ERR_UNKNOWN_KEY, "%sunknown key %s.%s; keys of [%s]: %s", prefix,
                        section, key, section, list);
}

/* Joins dir (may be NULL or "") and path; an absolute path stays as it is. NULL: no memory. */
static char *resolve_path(const char *dir, const char *path, size_t n)
{
    size_t nd = dir && path[0] != '/' ? strlen(dir) : 0;
    char *r = malloc(nd + n + 1);
    if (r) {
        if (nd)
            memcpy(r, dir, nd);
        memcpy(r + nd, path, n);
        r[nd + n] = '\0';
    }
    return r;
}

/* Reads the table that a path key names (text: the value, leading whitespace skipped) into
 * *table (an rb_torque_table * or rb_section_file * by the key); an empty value gives no table
 * (NULL). Relative paths start from base_dir. */
static rb_status read_path(const rb_key_def *k, const char *text, const char *prefix,
                           const char *base_dir, void **table, rb_error *err)
{
    *table = NULL;
    int n = trimmed_length(text);
    if (n == 0)
        return RB_OK;
    char *path = resolve_path(base_dir, text, (size_t)n);
    if (!path)
        return rb_error_set(err, RB_ERR_NOMEM, "%s%s.%s = '%.*s': out of memory", prefix,
                            k->section, k->key, n, text);
    rb_error inner = {RB_OK, ""};
    rb_status s;
    if (rb_key_index(k) == RB_KEY_BEAM_PROPERTIES) {
        rb_section_file *f = NULL;
        s = rb_section_file_read(path, &f, &inner);
        *table = f;
    } else {
        rb_torque_table *t = NULL;
        s = rb_torque_table_read(path, &t, &inner);
        *table = t;
    }
    if (s != RB_OK)
        rb_error_set(err, s, "%s%s.%s = '%.*s': %s", prefix, k->section, k->key, n, text,
                     inner.message);
    free(path);
    return s;
}

/* Frees the tables of a that b does not share (b NULL: all of them). */
static void free_tables_not_in(const rb_model_values *a, const rb_model_values *b)
{
    if (!b || a->torque_table != b->torque_table)
        rb_torque_table_destroy(a->torque_table);
    if (!b || a->section_file != b->section_file)
        rb_section_file_destroy(a->section_file);
}

/* Stores the table of a path key, freeing the one it replaces unless keep holds it. */
static void store_table(rb_model *m, rb_key_id id, void *table, const rb_model_values *keep)
{
    if (id == RB_KEY_BEAM_PROPERTIES) {
        if (!keep || m->values.section_file != keep->section_file)
            rb_section_file_destroy(m->values.section_file);
        m->values.section_file = table;
    } else {
        if (!keep || m->values.torque_table != keep->torque_table)
            rb_torque_table_destroy(m->values.torque_table);
        m->values.torque_table = table;
    }
}

/*
 * Sets section.key = value in m. base_dir: where relative paths start (NULL: the current
 * directory). keep: the values of the model that m is a scratch copy of, whose tables must not
 * be freed when a path key is replaced (NULL: none).
 */
static rb_status set_key(rb_model *m, const char *section, const char *key, const char *value,
                         const char *origin, int line, const char *base_dir,
                         const rb_model_values *keep, rb_error *err)
{
    if (!m || !section || !key || !value)
        return rb_error_set(err, RB_ERR_INVALID, "rb_model_set_key: NULL argument");
    char prefix[RB_WHERE_SIZE + 16];
    format_prefix(prefix, sizeof prefix, origin, line);
    const rb_key_def *k = rb_key_find(section, key);
    if (!k)
        return unknown_key_error(err, prefix, section, key);
    const char *text = skip_space(value);
    rb_key_id id = rb_key_index(k);
    if (k->type == RB_KEY_PATH) {
        /* motion.torque_file stores an rb_torque_table *, beam.properties an rb_section_file * */
        rb_key_id other = text[0] ? conflicting_key(m, id) : RB_KEY_COUNT;
        if (other != RB_KEY_COUNT)
            return conflict_error(err, prefix, m, k, text, other);
        void *table = NULL;
        rb_status s = read_path(k, text, prefix, base_dir, &table, err);
        if (s != RB_OK)
            return s;
        store_table(m, id, table, keep);
    } else {
        double v = 0.0;
        value_problem p = parse_value(k, text, &v);
        if (p != VALUE_OK)
            return value_error(err, prefix, k, text, p);
        rb_key_id other = conflicting_key(m, id);
        if (other != RB_KEY_COUNT)
            return conflict_error(err, prefix, m, k, text, other);
        rb_key_store(k, &m->values, v);
    }
    m->set[id] = true;
    format_where(m->where[id], sizeof m->where[id], origin, line);
    rb_error_clear(err);
    return RB_OK;
}

rb_status rb_model_set_key(rb_model *m, const char *section, const char *key, const char *value,
                           const char *origin, int line, rb_error *err)
{
    return one_line(err, set_key(m, section, key, value, origin, line, NULL, NULL, err));
}

rb_status rb_model_set(rb_model *m, const char *assignment, rb_error *err)
{
    if (!m || !assignment)
        return rb_error_set(err, RB_ERR_INVALID, "rb_model_set: NULL argument");
    size_t n = strlen(assignment);
    char *origin = malloc(n + 16), *copy = malloc(n + 1);
    if (!origin || !copy) {
        free(origin);
        free(copy);
        return rb_error_set(err, RB_ERR_NOMEM, "rb_model_set: out of memory");
    }
    snprintf(origin, n + 16, "--set '%s'", assignment);
    memcpy(copy, assignment, n + 1);
    rb_status s;
    char *eq = strchr(copy, '=');
    char *dot = eq ? memchr(copy, '.', (size_t)(eq - copy)) : NULL;
    if (!eq || !dot) {
        s = rb_error_set(err, RB_ERR_PARSE, "%s: syntax error: expected section.key=value", origin);
    } else {
        *eq = '\0';
        *dot = '\0';
        s = set_key(m, trim(copy), trim(dot + 1), eq + 1, origin, 0, NULL, NULL, err);
    }
    free(origin);
    free(copy);
    return one_line(err, s);
}

/* ---- model files ----------------------------------------------------------------------- */

/*
 * Files are parsed by inih: ini_parse_stream() with read_line() as its reader and
 * on_key_value() as its handler. Debian's libinih 55 was built with (found by experiment: a
 * probe program feeding ini_parse_stream() one case per option, plus the disassembly of
 * ini_parse_stream; none of it can be changed from here):
 *   INI_ALLOW_MULTILINE 1              an indented line continues the previous value;
 *   INI_ALLOW_INLINE_COMMENTS 1,       but only a ';' after whitespace starts one: "2 ; c" gives
 *   INI_INLINE_COMMENT_PREFIXES ";"    "2", while "2;c", "=; c" and "2 # c" stay in the value;
 *   INI_STOP_ON_FIRST_ERROR 0          parsing goes on after an error (handler returning 0 or a
 *                                      line without '='); the result is the first error's line;
 *   INI_CALL_HANDLER_ON_NEW_SECTION 0  a header never reaches the handler, so "[bem]" without
 *                                      keys would pass unnoticed;
 *   INI_ALLOW_NO_VALUE 0               a line without '=' or ':' is an error, no handler call;
 *   INI_MAX_LINE 200                   the reader gets num = 200: 199 characters and the NUL
 *                                      (a longer line would come back as several lines);
 *   INI_HANDLER_LINENO                 the .so does pass the line number as a 5th argument, but
 *                                      the installed <ini.h> declares the 4-argument handler
 *                                      (INI_HANDLER_LINENO 0), so it is no interface to rely
 *                                      on: the reader counts the lines.
 * Also hard-wired: ':' separates name and value like '=', a BOM on line 1 is skipped, header
 * lines are not trimmed ("[ beam ]" is section " beam ") and accept trailing text ("[beam] x").
 * Debian turned most of these options into writable globals (ini_allow_multiline,
 * ini_max_line, ...; not INI_CALL_HANDLER_ON_NEW_SECTION). They are process-wide, so setting
 * them would be neither thread-safe nor harmless to other inih users: we leave them at the
 * values above (the code below would also cope with multiline off, stop-on-first-error or
 * no-value on, and any line buffer size).
 *
 * Division of the work. read_line() reads the file with rb_line_reader (core/line_reader.h:
 * regular files only, at most RB_MODEL_FILE_MAX_BYTES, lines of at most RB_MODEL_LINE_MAX
 * characters, a read error is an error) and counts the lines. It
 *   - refuses NUL bytes, and removes the line end (LF or CRLF), the BOM and
 *     the indentation (so no line can become a continuation);
 *   - handles blank lines, comment lines and headers itself (validating the section, which it
 *     keeps in fp->section) and gives inih an empty line instead, so inih counts lines as we do;
 *   - gives inih every other line. inih splits it at '=', trims name and value, cuts a
 *     " ; comment" and finds a line without '=': it then does not call the handler, which
 *     read_line notices when asked for the next line (fp->pending);
 *   - splits at the first '=' itself the lines inih would read otherwise than our rules say: a
 *     ':' or ';' before the first '=' (inih reads "k: 1" as k = 1, "a:b = 1" as a = "b = 1" and
 *     "a ;b = 1" as a comment; for us ':' and ';' there are part of an, unknown, key), a first
 *     line that still starts with a BOM after ours (inih would skip that one too) and a line
 *     of 200 characters after the indentation (inih's buffer holds 199).
 * Either split ends in assign(), which cuts the value at any ';' (our comment rule: "2.5;c" is
 * 2.5, inih leaves that to us) and checks section, key and value against the key table.
 * The first error is kept in fp->status (its message in *fp->err); read_line then returns NULL,
 * which ends ini_parse_stream().
 */
typedef struct file_parser {
    rb_model *m; /* the scratch copy that receives the assignments */
    const char *path;
    char *dir;                   /* the directory part of path ("" or ".../"), for torque_file */
    const rb_model_values *keep; /* the values of the model read into (not the scratch) */
    rb_line_reader *in;
    rb_error *err;
    rb_status status;                    /* the first error, RB_OK while there is none */
    char *buf;                           /* the line read last (in the reader's buffer) */
    int line;                            /* number of the line read last */
    const char *text;                    /* that line, without line end and blanks (in buf) */
    bool pending;                        /* text went to inih, no handler call for it yet */
    char section[RB_MODEL_LINE_MAX + 1]; /* "" before the first header */
    int seen[RB_KEY_COUNT];              /* line of the key in this file, 0 if not yet */
} file_parser;

static rb_status parse_error(file_parser *fp, rb_status s, const char *what, const char *text)
{
    return rb_error_set(fp->err, s, "%s:%d: %s%s%s%s", fp->path, fp->line, what,
                        text ? " '" : "", text ? text : "", text ? "'" : "");
}

static rb_status syntax_error(file_parser *fp)
{
    return parse_error(fp, RB_ERR_PARSE,
                       "syntax error: expected 'key = value', '[section]' or a comment, got",
                       fp->text);
}

static bool is_comment_start(char c) { return c == ';' || c == '#'; }

static rb_status parse_header(file_parser *fp, char *line)
{
    char *close = strchr(line, ']');
    if (!close)
        return parse_error(fp, RB_ERR_PARSE, "syntax error: unterminated section header", line);
    const char *rest = skip_space(close + 1);
    if (*rest && !is_comment_start(*rest))
        return parse_error(fp, RB_ERR_PARSE,
                           "syntax error: unexpected text after section header", line);
    *close = '\0';
    const char *name = trim(line + 1);
    if (!rb_key_section_known(name)) {
        char hint[160], list[256];
        rb_key_suggest_section(name, hint, sizeof hint);
        rb_key_list_sections(list, sizeof list);
        return rb_error_set(fp->err, RB_ERR_UNKNOWN_KEY,
                            "%s:%d: unknown section [%s]%s; known sections: %s", fp->path,
                            fp->line, name, hint, list);
    }
    snprintf(fp->section, sizeof fp->section, "%s", name);
    return RB_OK;
}

/* "2e-3 # m": a '#' at the start of the value or after a blank starts a comment too (a '#'
 * inside a word, as in a file name "run#2.csv", does not). */
static void cut_hash_comment(char *value)
{
    for (char *c = value; *c; c++) {
        if (*c == '#' && (c == value || is_space(c[-1]))) {
            *c = '\0';
            return;
        }
    }
}

/* key = value_text in the current section (key trimmed, value_text as split off the line). */
static rb_status assign(file_parser *fp, const char *key, const char *value_text)
{
    char value[RB_MODEL_LINE_MAX + 1];
    snprintf(value, sizeof value, "%s", value_text);
    value[strcspn(value, ";")] = '\0'; /* "2.5;comment": inih cuts only at a ';' after a blank */
    cut_hash_comment(value);
    if (!key[0])
        return parse_error(fp, RB_ERR_PARSE, "syntax error: missing key before '='", NULL);
    if (!fp->section[0])
        return rb_error_set(fp->err, RB_ERR_PARSE, "%s:%d: key '%s' before any [section] header",
                            fp->path, fp->line, key);
    const rb_key_def *k = rb_key_find(fp->section, key);
    if (k && fp->seen[rb_key_index(k)])
        return rb_error_set(
            fp->err, RB_ERR_INVALID,
            "%s:%d: duplicate key %s.%s, already set at line %d (give each key once per file)",
            fp->path, fp->line, k->section, k->key, fp->seen[rb_key_index(k)]);
    rb_status s =
        set_key(fp->m, fp->section, key, value, fp->path, fp->line, fp->dir, fp->keep, fp->err);
    if (s == RB_OK)
        fp->seen[rb_key_index(k)] = fp->line;
    return s;
}

/* The reader's own split of fp->text at its first '=', for the lines inih would misread. */
static rb_status split_here(file_parser *fp)
{
    const char *eq = strchr(fp->text, '=');
    if (!eq)
        return syntax_error(fp);
    char key[RB_MODEL_LINE_MAX + 1]; /* fp->text has at most RB_MODEL_LINE_MAX characters */
    size_t n = (size_t)(eq - fp->text);
    memcpy(key, fp->text, n);
    key[n] = '\0';
    return assign(fp, trim(key), eq + 1);
}

/* Checks the line just read into fp->buf (len characters without its line end; the reader
 * refused longer lines than RB_MODEL_LINE_MAX), deals with it or sets *pass to the text inih is
 * to parse; *pass is shorter than `room` bytes. */
static rb_status take_line(file_parser *fp, size_t len, size_t room, const char **pass)
{
    *pass = "";
    if (strlen(fp->buf) != len)
        return parse_error(fp, RB_ERR_PARSE, "syntax error: NUL byte in line", NULL);
    char *raw = fp->buf;
    if (fp->line == 1 && strncmp(raw, "\xEF\xBB\xBF", 3) == 0)
        raw += 3; /* UTF-8 byte order mark */
    char *line = trim(raw); /* indented, inih would take the line as a continuation */
    fp->text = line;
    if (!line[0] || is_comment_start(line[0]))
        return RB_OK;
    if (line[0] == '[')
        return parse_header(fp, line);
    char first = line[strcspn(line, "=:;")];
    bool bom = fp->line == 1 && strncmp(line, "\xEF\xBB\xBF", 3) == 0; /* inih skips a 2nd */
    if (first == ':' || first == ';' || bom || strlen(line) >= room)
        return split_here(fp);
    *pass = line;
    fp->pending = true;
    return RB_OK;
}

static rb_status out_of_memory(file_parser *fp)
{
    return rb_error_set(fp->err, RB_ERR_NOMEM, "reading model file '%s': out of memory",
                        fp->path);
}

/* inih's reader (fgets-like): the next line for inih in str (at most num - 1 characters),
 * or NULL at the end of the file and after the first error. */
static char *read_line(char *str, int num, void *stream)
{
    file_parser *fp = stream;
    if (fp->status == RB_OK && fp->pending) /* inih did not pass the last line on: no '=' */
        fp->status = syntax_error(fp);
    if (fp->status != RB_OK)
        return NULL;
    if (num < 1) {
        fp->status = rb_error_set(fp->err, RB_ERR_PARSE,
                                  "%s: inih offers a line buffer of %d bytes", fp->path, num);
        return NULL;
    }
    size_t n;
    fp->status = rb_line_reader_next(fp->in, &fp->buf, &n, fp->err);
    if (fp->status != RB_OK || !fp->buf)
        return NULL;
    fp->line = rb_line_reader_line(fp->in);
    const char *pass;
    fp->status = take_line(fp, n, (size_t)num, &pass);
    if (fp->status != RB_OK)
        return NULL;
    memcpy(str, pass, strlen(pass) + 1);
    return str;
}

/* inih's handler: name = value split off the line read last. */
static int on_key_value(void *user, const char *section, const char *name, const char *value)
{
    file_parser *fp = user;
    (void)section; /* always "": inih never sees a header, the section is fp->section */
    if (fp->status != RB_OK)
        return 0;
    if (!name)
        return 1; /* a new-section call (not in this build); headers are checked already */
    /* inih split the line as expected when name is its start; otherwise (a value-less call or
     * a continuation, which other builds or locales might produce) the reader splits it. */
    bool as_expected = fp->pending && value && strncmp(fp->text, name, strlen(name)) == 0;
    fp->pending = false;
    fp->status = as_expected ? assign(fp, name, value) : split_here(fp);
    return fp->status == RB_OK;
}

/* Parses the whole file into fp->m; stops at the first error. */
static rb_status parse_file(file_parser *fp)
{
    int r = ini_parse_stream(read_line, fp, on_key_value, fp);
    if (fp->status == RB_OK && fp->pending) /* a build that stops at its first error */
        fp->status = syntax_error(fp);
    if (fp->status == RB_OK && r != 0) /* not expected: every error inih finds is seen above */
        fp->status = r < 0 ? out_of_memory(fp)
                           : rb_error_set(fp->err, RB_ERR_PARSE, "%s:%d: syntax error",
                                          fp->path, r);
    fp->buf = NULL;
    return fp->status;
}

/* The directory part of path, with its final '/' ("" when there is none); NULL: no memory. */
static char *directory_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    return resolve_path(NULL, path, slash ? (size_t)(slash - path) + 1 : 0);
}

static rb_status read_ini(rb_model *m, const char *path, rb_error *err)
{
    rb_line_reader *in;
    rb_status opened = rb_line_reader_open(&in, path, "model file", RB_MODEL_LINE_MAX,
                                           RB_MODEL_FILE_MAX_BYTES, err);
    if (opened != RB_OK)
        return opened;
    file_parser *fp = calloc(1, sizeof *fp);
    rb_model *scratch = malloc(sizeof *scratch);
    char *dir = directory_of(path);
    rb_status s;
    if (!fp || !scratch || !dir) {
        s = rb_error_set(err, RB_ERR_NOMEM, "reading model file '%s': out of memory", path);
    } else {
        *scratch = *m; /* shares m's tables until the file sets their keys */
        fp->m = scratch;
        fp->path = path;
        fp->dir = dir;
        fp->keep = &m->values;
        fp->in = in;
        fp->err = err;
        s = parse_file(fp);
        if (s == RB_OK) {
            free_tables_not_in(&m->values, &scratch->values);
            *m = *scratch;
            rb_error_clear(err);
        } else {
            free_tables_not_in(&scratch->values, &m->values);
        }
    }
    free(dir);
    free(scratch);
    free(fp);
    rb_line_reader_close(in);
    return s;
}

rb_status rb_model_read_ini(rb_model *m, const char *path, rb_error *err)
{
    if (!m || !path)
        return rb_error_set(err, RB_ERR_INVALID, "rb_model_read_ini: NULL argument");
    return one_line(err, read_ini(m, path, err));
}

/* ---- resolution ------------------------------------------------------------------------- */

/* A and I from width and height, when either was set (the other keeps its default). */
static rb_status resolve_section(const rb_model *m, rb_params *p, rb_error *err)
{
    if (!m->set[RB_KEY_BEAM_WIDTH] && !m->set[RB_KEY_BEAM_HEIGHT])
        return RB_OK;
    double b = m->values.width, h = m->values.height;
    p->beam.area = RB_RECT_AREA(b, h);
    p->beam.second_moment = RB_RECT_SECOND_MOMENT(b, h);
    const rb_key_def *ka = rb_key_get(RB_KEY_BEAM_AREA);
    const rb_key_def *ki = rb_key_get(RB_KEY_BEAM_SECOND_MOMENT);
    if (isfinite(p->beam.area) && rb_key_in_range(ka, p->beam.area) &&
        isfinite(p->beam.second_moment) && rb_key_in_range(ki, p->beam.second_moment))
        return RB_OK;
    return rb_error_set(err, RB_ERR_RANGE,
                        "beam.width = %g and beam.height = %g give beam.area = %g and "
                        "beam.second_moment = %g: out of range, accepted: %s (%s), %s (%s)",
                        b, h, p->beam.area, p->beam.second_moment, ka->range.text, ka->unit,
                        ki->range.text, ki->unit);
}

/*
 * The property table of beam.properties into p: its last station must be beam.length when that
 * was set (within RB_STATION_LENGTH_TOL), else it gives beam.length.
 */
static void format_number(char *buf, size_t size, double v);

static rb_status resolve_table(const rb_model *m, rb_params *p, rb_error *err)
{
    const rb_section_file *f = m->values.section_file;
    if (!f)
        return RB_OK;
    const rb_section_table *t = &f->table;
    const double last = t->station[t->n - 1];
    if (m->set[RB_KEY_BEAM_LENGTH] && !(fabs(last - p->beam.length) <= RB_STATION_LENGTH_TOL * p->beam.length)) {
        char a[32], b[32];
        format_number(a, sizeof a, last);
        format_number(b, sizeof b, p->beam.length);
        return rb_error_set(err, RB_ERR_RANGE,
                            "%s: beam.properties = '%s': %s:%d: the last station %s m must be "
                            "beam.length = %s m (set at %s)",
                            m->where[RB_KEY_BEAM_PROPERTIES], f->path, f->path, f->last_line, a, b,
                            m->where[RB_KEY_BEAM_LENGTH]);
    }
    if (!m->set[RB_KEY_BEAM_LENGTH])
        p->beam.length = last;
    p->sections = *t;
    return RB_OK;
}

const char *rb_model_properties_path(const rb_model *m)
{
    return m && m->values.section_file ? m->values.section_file->path : NULL;
}

const char *rb_model_torque_path(const rb_model *m)
{
    return m && m->values.torque_table ? m->values.torque_table->path : NULL;
}

rb_status rb_model_params(const rb_model *m, rb_params *out, rb_error *err)
{
    if (!m || !out)
        return rb_error_set(err, RB_ERR_INVALID, "rb_model_params: NULL argument");
    rb_params p = m->values.params;
    rb_status s = resolve_section(m, &p, err);
    if (s == RB_OK)
        s = resolve_table(m, &p, err);
    if (s == RB_OK)
        s = rb_params_check(&p, err);
    if (s == RB_OK)
        *out = p;
    return s;
}

/* ---- simulation options ------------------------------------------------------------------- */

/* beam.length as rb_model_params resolves it: the last station of a table when not set. */
static double model_length(const rb_model *m)
{
    const rb_section_file *f = m->values.section_file;
    if (f && !m->set[RB_KEY_BEAM_LENGTH])
        return f->table.station[f->table.n - 1];
    return m->values.params.beam.length;
}

/* The shortest of %.15g, %.16g and %.17g that reads back as v. */
static void format_number(char *buf, size_t size, double v)
{
    for (int digits = 15; digits <= 17; digits++) {
        snprintf(buf, size, "%.*g", digits, v);
        if (strtod(buf, NULL) == v)
            return;
    }
}

/* "set at model.ini:3", "set at --set '...'" or "default". */
static void format_origin(char *buf, size_t size, const rb_model *m, rb_key_id id)
{
    if (m->set[id])
        snprintf(buf, size, "set at %s", m->where[id]);
    else
        snprintf(buf, size, "default");
}

/* "key = value unit (set at ...)" of a numeric key as resolved (value v). */
static void describe(char *buf, size_t size, const rb_model *m, rb_key_id id, double v,
                     const char *default_text)
{
    const rb_key_def *k = rb_key_get(id);
    char num[32], origin[RB_WHERE_SIZE + 16];
    format_number(num, sizeof num, v);
    if (!m->set[id] && default_text)
        snprintf(origin, sizeof origin, "default: %s", default_text);
    else
        format_origin(origin, sizeof origin, m, id);
    snprintf(buf, size, "%s.%s = %s %s (%s)", k->section, k->key, num, k->unit, origin);
}

/* The consistency checks between keys that rb_sim_options_check would report without saying
 * where the keys were set. */
static rb_status cross_check(const rb_model *m, const rb_sim_options *o, rb_error *err)
{
    char a[RB_WHERE_SIZE + 96], b[RB_WHERE_SIZE + 96];
    if (!(o->step <= o->duration)) {
        describe(a, sizeof a, m, RB_KEY_OUTPUT_STEP, o->step, NULL);
        describe(b, sizeof b, m, RB_KEY_OUTPUT_DURATION, o->duration, NULL);
        return rb_error_set(err, RB_ERR_RANGE, "%s: out of range, accepted: <= %s", a, b);
    }
    const double lp = o->control.ppf_patch_length, L = model_length(m);
    if (!(lp > 0 && lp < L)) {
        describe(a, sizeof a, m, RB_KEY_PPF_PATCH_LENGTH, lp, "beam.length / 10");
        describe(b, sizeof b, m, RB_KEY_BEAM_LENGTH, L, NULL);
        return rb_error_set(err, RB_ERR_RANGE, "%s: out of range, accepted: > 0 and < %s", a, b);
    }
    if (o->control.delay > 0 && !(o->control.sample_time > 0)) {
        describe(a, sizeof a, m, RB_KEY_CONTROL_DELAY, o->control.delay, NULL);
        describe(b, sizeof b, m, RB_KEY_CONTROL_SAMPLE_TIME, o->control.sample_time, NULL);
        return rb_error_set(err, RB_ERR_INVALID,
                            "%s: a delay needs a digital controller, accepted: 0 while %s", a, b);
    }
    return RB_OK;
}

static rb_status sim_options(const rb_model *m, rb_sim_options *out, rb_error *err)
{
    if (!m || !out)
        return rb_error_set(err, RB_ERR_INVALID, "rb_model_sim_options: NULL argument");
    const rb_model_values *v = &m->values;
    rb_sim_options o;
    rb_sim_options_default(&o); /* every field is set below; this covers any added later */
    o.model = (rb_dyn_model)v->model_type;
    o.profile = (rb_motion_profile)v->profile;
    o.speed = v->speed;
    o.spinup_time = v->spinup_time;
    o.torque = v->torque; /* the table of motion.torque_file, when given, takes precedence */
    const rb_torque_table *table = v->torque_table;
    o.torque_t = table ? table->t : NULL;
    o.torque_v = table ? table->v : NULL;
    o.torque_n = table ? table->n : 0;
    o.tip_deflection = v->tip_deflection;
    o.rtol = v->rtol;
    o.atol = v->atol;
    o.duration = v->duration;
    o.step = v->step;
    o.max_steps = v->max_steps;
    o.method = (rb_solver_method)v->method;
    rb_control_options *c = &o.control;
    c->ppf_enabled = v->ppf_enabled;
    c->ppf_gain = v->ppf_gain;
    c->ppf_damping = v->ppf_damping;
    c->ppf_frequency = v->ppf_frequency;
    c->ppf_patch_length = m->set[RB_KEY_PPF_PATCH_LENGTH]
                              ? v->ppf_patch_length
                              : RB_DEFAULT_PATCH_FRACTION * model_length(m);
    c->mef_enabled = v->mef_enabled;
    c->mef_g1 = v->mef_g1;
    c->mef_g2 = v->mef_g2;
    c->mef_g3 = v->mef_g3;
    c->sample_time = v->sample_time;
    c->delay = v->delay;
    rb_status s = cross_check(m, &o, err);
    if (s == RB_OK)
        s = rb_sim_options_check(&o, err);
    if (s != RB_OK)
        return s;
    *out = o;
    rb_error_clear(err);
    return RB_OK;
}

rb_status rb_model_sim_options(const rb_model *m, rb_sim_options *out, rb_error *err)
{
    return one_line(err, sim_options(m, out, err));
}

rb_status rb_model_analysis_options(const rb_model *m, rb_analysis_options *out, rb_error *err)
{
    if (!m || !out) return rb_error_set(err, RB_ERR_INVALID, "rb_model_analysis_options: NULL argument");
    rb_sim_options o;
    rb_status st = rb_model_sim_options(m, &o, err);
    if (st == RB_OK) rb_sim_options_analysis(&o, out);
    return st;
}
