/* Tests of the model layer: Table 1 defaults, key table, model files and --set overrides. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "model/keys.h"
#include "rotbeam.h"

#define DATA(name) ROTBEAM_TEST_DATA "/" name

/* ---- helpers ------------------------------------------------------------------------------ */

#define assert_contains(text, part) assert_contains_((text), (part), __FILE__, __LINE__)
static void assert_contains_(const char *text, const char *part, const char *file, int line)
{
    if (!strstr(text, part)) {
        print_error("%s:%d: message \"%s\" lacks \"%s\"\n", file, line, text, part);
        _fail(file, line);
    }
}

static void assert_close(double got, double want, double rel)
{
    if (!(fabs(got - want) <= rel * fabs(want))) {
        print_error("got %.17g, want %.17g (relative tolerance %g)\n", got, want, rel);
        fail();
    }
}

static rb_model *new_model(void)
{
    rb_model *m = NULL;
    rb_error err;
    assert_int_equal(rb_model_create(&m, &err), RB_OK);
    assert_non_null(m);
    return m;
}

static rb_params params_of(const rb_model *m)
{
    rb_params p;
    rb_error err;
    rb_status s = rb_model_params(m, &p, &err);
    if (s != RB_OK)
        print_error("rb_model_params: %s\n", err.message);
    assert_int_equal(s, RB_OK);
    return p;
}

static void assert_params_equal(const rb_params *a, const rb_params *b)
{
    assert_true(a->beam.density == b->beam.density);
    assert_true(a->beam.youngs_modulus == b->beam.youngs_modulus);
    assert_true(a->beam.area == b->beam.area);
    assert_true(a->beam.second_moment == b->beam.second_moment);
    assert_true(a->beam.length == b->beam.length);
    assert_true(a->hub.inertia == b->hub.inertia);
    assert_true(a->hub.radius == b->hub.radius);
    assert_int_equal(a->elements, b->elements);
}

/* Applies `assignment` and expects it to fail with `status` and a message with every part. */
static void expect_set_error(const char *assignment, rb_status status, const char *part1,
                             const char *part2)
{
    rb_model *m = new_model();
    rb_params before = params_of(m);
    rb_error err = {RB_OK, ""};
    rb_status s = rb_model_set(m, assignment, &err);
    if (s != status)
        print_error("--set '%s': got %s (%s)\n", assignment, rb_status_name(s), err.message);
    assert_int_equal(s, status);
    assert_int_equal(err.status, status);
    assert_null(strchr(err.message, '\n'));
    char origin[256];
    snprintf(origin, sizeof origin, "--set '%s': ", assignment);
    assert_true(strncmp(err.message, origin, strlen(origin)) == 0);
    if (part1)
        assert_contains(err.message, part1);
    if (part2)
        assert_contains(err.message, part2);
    rb_params after = params_of(m); /* a failed set leaves the model unchanged */
    assert_params_equal(&before, &after);
    rb_model_destroy(m);
}

static void expect_set_ok(rb_model *m, const char *assignment)
{
    rb_error err;
    rb_status s = rb_model_set(m, assignment, &err);
    if (s != RB_OK)
        print_error("--set '%s': %s\n", assignment, err.message);
    assert_int_equal(s, RB_OK);
}

/* Reads data file `name` and expects `status`, a message starting "<path>:<line>: " (line > 0)
 * and containing the parts. */
static void expect_file_error(const char *path, int line, rb_status status, const char *part1,
                              const char *part2)
{
    rb_model *m = new_model();
    rb_params before = params_of(m);
    rb_error err = {RB_OK, ""};
    rb_status s = rb_model_read_ini(m, path, &err);
    if (s != status)
        print_error("%s: got %s (%s)\n", path, rb_status_name(s), err.message);
    assert_int_equal(s, status);
    assert_int_equal(err.status, status);
    assert_null(strchr(err.message, '\n'));
    char where[512];
    snprintf(where, sizeof where, "%s:%d: ", path, line);
    if (line > 0 && strncmp(err.message, where, strlen(where)) != 0) {
        print_error("message \"%s\" does not start with \"%s\"\n", err.message, where);
        fail();
    }
    if (part1)
        assert_contains(err.message, part1);
    if (part2)
        assert_contains(err.message, part2);
    rb_params after = params_of(m); /* a failed read leaves the model unchanged */
    assert_params_equal(&before, &after);
    rb_model_destroy(m);
}

/* Writes `len` bytes to a fresh temporary file; returns its path in buf. */
static void write_temp(char *buf, size_t size, const char *content, size_t len)
{
    snprintf(buf, size, "/tmp/test_model_XXXXXX");
    int fd = mkstemp(buf);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(content, 1, len, f), len);
    assert_int_equal(fclose(f), 0);
}

/* ---- Table 1 ------------------------------------------------------------------------------- */

static void test_defaults_are_table1(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    double b = 1e-3, h = 0.10;
    assert_true(p.beam.density == 2700.0);
    assert_true(p.beam.youngs_modulus == 71e9);
    assert_close(p.beam.area, 1e-4, 1e-15);
    assert_true(p.beam.area == b * h);
    assert_close(p.beam.second_moment, h * pow(b, 3) / 12.0, 1e-15);
    assert_close(p.beam.second_moment, 8.333333333333333e-12, 1e-15);
    assert_true(fabs(p.beam.second_moment - 8.33e-12) > 1e-15); /* not the rounded print */
    assert_true(p.beam.length == 1.10);
    assert_true(p.hub.inertia == 3.84);
    assert_true(p.hub.radius == 0.1);
    assert_int_equal(p.elements, 20);

    rb_error err;
    assert_int_equal(rb_params_check(&p, &err), RB_OK);
    rb_model *m = new_model();
    rb_params q = params_of(m);
    assert_params_equal(&p, &q);
    rb_model_destroy(m);
}

static void test_time_scale_table1(void **state)
{
    (void)state;
    rb_params p;
    rb_params_default(&p);
    /* By hand: rho A = 2700 * 1e-4 = 0.27 kg/m, EI = 71e9 * 0.1 * 1e-9 / 12 = 7.1/12 N m^2,
     * L^4 = 1.1^4 = 1.4641 m^4, so T^2 = 0.27 * 1.4641 * 12 / 7.1 = 0.66812450704... s^2. */
    double t = rb_params_time_scale(&p);
    assert_close(t, sqrt(0.27 * 1.4641 * 12.0 / 7.1), 1e-14);
    assert_close(t, 0.8173888, 1e-6);
    /* The first clamped non-rotating frequency, 3.5160 / T, is NOTES.md's 4.30 rad/s. */
    assert_close(3.5160 / t, 4.30, 2e-3);
    assert_true(isnan(rb_params_time_scale(NULL)));
}

static void test_table1_file_equals_defaults(void **state)
{
    (void)state;
    rb_model *m = new_model();
    rb_error err;
    rb_status s = rb_model_read_ini(m, DATA("table1.ini"), &err);
    if (s != RB_OK)
        print_error("%s\n", err.message);
    assert_int_equal(s, RB_OK);
    rb_params p = params_of(m), d;
    rb_params_default(&d);
    assert_params_equal(&p, &d);
    rb_model_destroy(m);
}

static void test_kane_file(void **state)
{
    (void)state;
    rb_model *m = new_model();
    rb_error err;
    rb_status s = rb_model_read_ini(m, DATA("kane.ini"), &err);
    if (s != RB_OK)
        print_error("%s\n", err.message);
    assert_int_equal(s, RB_OK);
    rb_params p = params_of(m);
    assert_close(p.beam.density * p.beam.area, 1.2, 1e-14);
    assert_close(p.beam.youngs_modulus * p.beam.area, 2.8e7, 1e-14);
    assert_close(p.beam.youngs_modulus * p.beam.second_moment, 1.4e4, 1e-14);
    assert_true(p.beam.length == 10.0);
    assert_true(p.hub.radius == 0.0);
    assert_true(p.hub.inertia == 0.0);
    rb_model_destroy(m);
}

/* ---- rb_params_check ------------------------------------------------------------------- */

static void expect_check_error(rb_params p, const char *part1, const char *part2)
{
    rb_error err = {RB_OK, ""};
    assert_int_equal(rb_params_check(&p, &err), RB_ERR_RANGE);
    assert_int_equal(err.status, RB_ERR_RANGE);
    assert_contains(err.message, part1);
    assert_contains(err.message, part2);
}

static void test_params_check(void **state)
{
    (void)state;
    rb_params d, p;
    rb_params_default(&d);
    p = d, p.beam.density = 0;
    expect_check_error(p, "beam.density = 0: out of range", "accepted: > 0 (kg/m^3)");
    p = d, p.beam.youngs_modulus = -1;
    expect_check_error(p, "beam.youngs_modulus = -1", "> 0 (N/m^2)");
    p = d, p.beam.area = NAN;
    expect_check_error(p, "beam.area = nan: not a finite number", "> 0 (m^2)");
    p = d, p.beam.second_moment = INFINITY;
    expect_check_error(p, "beam.second_moment = inf: not a finite number", "> 0 (m^4)");
    p = d, p.beam.length = 0;
    expect_check_error(p, "beam.length = 0", "> 0 (m)");
    p = d, p.hub.inertia = -1e-9;
    expect_check_error(p, "hub.inertia = -1e-09", ">= 0 (kg m^2)");
    p = d, p.hub.radius = -0.5;
    expect_check_error(p, "hub.radius = -0.5", ">= 0 (m)");
    p = d, p.elements = 0;
    expect_check_error(p, "mesh.elements = 0", "accepted: integer 1 .. 100000");
    p = d, p.elements = 100001;
    expect_check_error(p, "mesh.elements = 100001", "integer 1 .. 100000");

    rb_error err;
    p = d, p.hub.inertia = 0, p.hub.radius = 0, p.elements = 100000;
    assert_int_equal(rb_params_check(&p, &err), RB_OK);
    p.elements = 1;
    assert_int_equal(rb_params_check(&p, &err), RB_OK);
    assert_int_equal(rb_params_check(NULL, &err), RB_ERR_INVALID);
    assert_int_equal(rb_params_check(&p, NULL), RB_OK);
}

/* ---- the key table ------------------------------------------------------------------------- */

static void test_key_table(void **state)
{
    (void)state;
    assert_int_equal(rb_model_key_count(), 10);
    assert_int_equal(rb_model_key_count(), RB_KEY_COUNT);
    rb_params d;
    rb_params_default(&d);
    rb_model_values dv;
    rb_key_defaults(&dv);
    assert_true(dv.params.beam.density == d.beam.density);
    for (int i = 0; i < rb_model_key_count(); i++) {
        rb_key_info info;
        assert_int_equal(rb_model_key_info(i, &info), RB_OK);
        assert_true(info.section && info.section[0] && info.key && info.key[0]);
        assert_true(info.unit && info.unit[0]);
        assert_true(info.range && info.range[0]);
        assert_true(info.doc && strlen(info.doc) > 10);
        assert_true(isfinite(info.default_value));
        /* lower-case names, no duplicates, sections contiguous */
        for (const char *c = info.key; *c; c++)
            assert_true((*c >= 'a' && *c <= 'z') || (*c >= '0' && *c <= '9') || *c == '_');
        for (int j = 0; j < i; j++) {
            rb_key_info o;
            rb_model_key_info(j, &o);
            assert_false(strcmp(o.section, info.section) == 0 && strcmp(o.key, info.key) == 0);
            if (strcmp(o.section, info.section) == 0) {
                for (int k = j + 1; k < i; k++) {
                    rb_key_info between;
                    rb_model_key_info(k, &between);
                    assert_string_equal(between.section, info.section);
                }
            }
        }
        /* the default is valid and round-trips through a --set style assignment */
        const rb_key_def *k = rb_key_find(info.section, info.key);
        assert_non_null(k);
        assert_true(rb_key_in_range(k, info.default_value));
        assert_true(rb_key_value(k, &dv) == info.default_value);
    }
    /* rb_params holds everything but the rectangle sides */
    for (int i = 0; i < RB_KEY_COUNT; i++) {
        const rb_key_def *k = rb_key_get((rb_key_id)i);
        bool side = i == RB_KEY_BEAM_WIDTH || i == RB_KEY_BEAM_HEIGHT;
        assert_int_equal(k->in_params, !side);
        assert_int_equal(rb_key_index(k), i);
    }
    assert_null(rb_key_get(RB_KEY_COUNT));
    rb_key_info info;
    assert_int_equal(rb_model_key_info(-1, &info), RB_ERR_INVALID);
    assert_int_equal(rb_model_key_info(rb_model_key_count(), &info), RB_ERR_INVALID);
    assert_int_equal(rb_model_key_info(0, NULL), RB_ERR_INVALID);
}

/* The range text of every key says what the numbers say. */
static void test_range_texts_match_numbers(void **state)
{
    (void)state;
    for (int i = 0; i < RB_KEY_COUNT; i++) {
        const rb_key_def *k = rb_key_get((rb_key_id)i);
        const rb_key_range *r = &k->range;
        char want[128];
        const char *type = k->type == RB_KEY_INT ? "integer " : "";
        if (isinf(r->max))
            snprintf(want, sizeof want, "%s%s %g", type, r->min_inclusive ? ">=" : ">", r->min);
        else
            snprintf(want, sizeof want, "%s%g .. %g", type, r->min, r->max);
        assert_string_equal(r->text, want);
        if (!isinf(r->max))
            assert_true(r->min_inclusive && r->max_inclusive);
        /* the boundary behaves as the text says */
        assert_int_equal(rb_key_in_range(k, r->min), r->min_inclusive);
        assert_false(rb_key_in_range(k, NAN));
    }
}

static void test_every_key_settable(void **state)
{
    (void)state;
    for (int i = 0; i < rb_model_key_count(); i++) {
        rb_key_info info;
        rb_model_key_info(i, &info);
        rb_model *m = new_model();
        rb_error err;
        char value[64];
        snprintf(value, sizeof value, "%.17g", info.default_value);
        rb_status s = rb_model_set_key(m, info.section, info.key, value, "test", 1, &err);
        if (s != RB_OK)
            print_error("%s.%s = %s: %s\n", info.section, info.key, value, err.message);
        assert_int_equal(s, RB_OK);
        /* below the minimum is always refused, with the range text in the message */
        const rb_key_def *k = rb_key_find(info.section, info.key);
        snprintf(value, sizeof value, "%.17g", k->range.min - 1.0);
        assert_int_equal(rb_model_set_key(m, info.section, info.key, value, "test", 7, &err),
                         RB_ERR_RANGE);
        assert_contains(err.message, "test:7: ");
        assert_contains(err.message, info.key);
        assert_contains(err.message, info.range);
        rb_model_destroy(m);
    }
}

/* ---- --set --------------------------------------------------------------------------------- */

static void test_set_basic(void **state)
{
    (void)state;
    rb_model *m = new_model();
    expect_set_ok(m, "beam.length=2");
    assert_true(params_of(m).beam.length == 2.0);
    expect_set_ok(m, "  beam.length =  2.5  ");
    assert_true(params_of(m).beam.length == 2.5);
    expect_set_ok(m, "hub.inertia=0");
    expect_set_ok(m, "hub.radius=-0"); /* -0 is zero, accepted and stored as +0 */
    assert_true(params_of(m).hub.inertia == 0.0);
    assert_false(signbit(params_of(m).hub.radius));
    expect_set_ok(m, "mesh.elements=100000");
    assert_int_equal(params_of(m).elements, 100000);
    expect_set_ok(m, "mesh.elements=+1");
    assert_int_equal(params_of(m).elements, 1);
    expect_set_ok(m, "beam.youngs_modulus=7.1E10");
    assert_true(params_of(m).beam.youngs_modulus == 71e9);

    rb_error err;
    assert_int_equal(rb_model_set(NULL, "beam.length=1", &err), RB_ERR_INVALID);
    assert_int_equal(rb_model_set(m, NULL, &err), RB_ERR_INVALID);
    assert_int_equal(rb_model_set_key(m, "beam", NULL, "1", "x", 0, &err), RB_ERR_INVALID);
    assert_int_equal(rb_model_set(m, "beam.length=3", NULL), RB_OK);
    /* the message stays on one line whatever the assignment holds */
    assert_int_equal(rb_model_set(m, "beam.length=1\n2", &err), RB_ERR_INVALID);
    assert_null(strchr(err.message, '\n'));
    assert_contains(err.message, "beam.length = 1 2: not a number");
    rb_model_destroy(m);
    rb_model_destroy(NULL);
}

static void test_set_range_message(void **state)
{
    (void)state;
    rb_model *m = new_model();
    rb_error err;
    assert_int_equal(rb_model_set(m, "beam.length=-1", &err), RB_ERR_RANGE);
    assert_string_equal(
        err.message, "--set 'beam.length=-1': beam.length = -1: out of range, accepted: > 0 (m)");
    rb_model_destroy(m);
}

static void test_set_errors(void **state)
{
    (void)state;
    /* non-finite and unrepresentable */
    expect_set_error("beam.length=nan", RB_ERR_RANGE, "beam.length = nan: not a finite number",
                     "> 0 (m)");
    expect_set_error("beam.density=inf", RB_ERR_RANGE, "beam.density = inf: not a finite number",
                     "> 0 (kg/m^3)");
    expect_set_error("beam.area=-Infinity", RB_ERR_RANGE, "not a finite number", "> 0 (m^2)");
    expect_set_error("beam.length=1e999", RB_ERR_RANGE, "beam.length = 1e999: out of range",
                     "> 0 (m)");
    expect_set_error("beam.length=1e-999", RB_ERR_RANGE, "beam.length = 1e-999: out of range",
                     "> 0 (m)");
    /* outside the range */
    expect_set_error("beam.density=0", RB_ERR_RANGE, "beam.density = 0: out of range",
                     "accepted: > 0 (kg/m^3)");
    expect_set_error("beam.youngs_modulus=-71e9", RB_ERR_RANGE, "beam.youngs_modulus = -71e9",
                     "> 0 (N/m^2)");
    expect_set_error("beam.area=0", RB_ERR_RANGE, "beam.area = 0", "> 0 (m^2)");
    expect_set_error("beam.second_moment=-1e-12", RB_ERR_RANGE, "beam.second_moment = -1e-12",
                     "> 0 (m^4)");
    expect_set_error("beam.length=0", RB_ERR_RANGE, "beam.length = 0", "> 0 (m)");
    expect_set_error("beam.width=0", RB_ERR_RANGE, "beam.width = 0", "> 0 (m)");
    expect_set_error("beam.height=-1", RB_ERR_RANGE, "beam.height = -1", "> 0 (m)");
    expect_set_error("hub.inertia=-1", RB_ERR_RANGE, "hub.inertia = -1: out of range",
                     ">= 0 (kg m^2)");
    expect_set_error("hub.radius=-1e-3", RB_ERR_RANGE, "hub.radius = -1e-3", ">= 0 (m)");
    /* not a number */
    expect_set_error("beam.length=1.1x", RB_ERR_INVALID, "beam.length = 1.1x: not a number",
                     "> 0 (m)");
    expect_set_error("beam.length=", RB_ERR_INVALID, "beam.length: missing value", "> 0 (m)");
    expect_set_error("beam.length=   ", RB_ERR_INVALID, "missing value", "> 0 (m)");
    expect_set_error("beam.length=1,1", RB_ERR_INVALID, "= 1,1: not a number", "> 0 (m)");
    expect_set_error("beam.length=two", RB_ERR_INVALID, "= two: not a number", "> 0 (m)");
    expect_set_error("beam.length=1 2", RB_ERR_INVALID, "= 1 2: not a number", NULL);
    /* integers */
    expect_set_error("mesh.elements=2.5", RB_ERR_INVALID, "mesh.elements = 2.5: not an integer",
                     "accepted: integer 1 .. 100000");
    expect_set_error("mesh.elements=1e3", RB_ERR_INVALID, "not an integer", "integer 1 .. 100000");
    expect_set_error("mesh.elements=20abc", RB_ERR_INVALID, "mesh.elements = 20abc: not a number",
                     NULL);
    expect_set_error("mesh.elements=0", RB_ERR_RANGE, "mesh.elements = 0: out of range",
                     "integer 1 .. 100000");
    expect_set_error("mesh.elements=100001", RB_ERR_RANGE, "mesh.elements = 100001: out of range",
                     NULL);
    expect_set_error("mesh.elements=-3", RB_ERR_RANGE, "mesh.elements = -3", NULL);
    expect_set_error("mesh.elements=99999999999999999999999", RB_ERR_RANGE, "out of range", NULL);
    /* names */
    expect_set_error("beam.densty=2700", RB_ERR_UNKNOWN_KEY, "unknown key beam.densty",
                     "(did you mean beam.density?)");
    expect_set_error("beam.Length=2", RB_ERR_UNKNOWN_KEY, "unknown key beam.Length",
                     "did you mean beam.length?");
    expect_set_error("beam.inertia=2", RB_ERR_UNKNOWN_KEY, "unknown key beam.inertia",
                     "did you mean hub.inertia?");
    expect_set_error("beam.colour=red", RB_ERR_UNKNOWN_KEY, "unknown key beam.colour",
                     "keys of [beam]: density, youngs_modulus");
    expect_set_error("bem.length=2", RB_ERR_UNKNOWN_KEY, "unknown section [bem]",
                     "did you mean beam.length?");
    expect_set_error("solver.steps=2", RB_ERR_UNKNOWN_KEY, "unknown section [solver]",
                     "known sections: beam, hub, mesh");
    expect_set_error("BEAM.length=2", RB_ERR_UNKNOWN_KEY, "unknown section [BEAM]", NULL);
    /* syntax */
    expect_set_error("beam.length", RB_ERR_PARSE, "expected section.key=value", NULL);
    expect_set_error("length=2", RB_ERR_PARSE, "expected section.key=value", NULL);
    expect_set_error("", RB_ERR_PARSE, "expected section.key=value", NULL);
}

static void test_override_order(void **state)
{
    (void)state;
    char path[64];
    const char *text = "[beam]\nlength = 2\n[mesh]\nelements = 30\n";
    write_temp(path, sizeof path, text, strlen(text));
    rb_model *m = new_model();
    rb_error err;
    assert_int_equal(rb_model_read_ini(m, path, &err), RB_OK);
    assert_true(params_of(m).beam.length == 2.0);
    expect_set_ok(m, "beam.length=3");
    assert_true(params_of(m).beam.length == 3.0);
    expect_set_ok(m, "beam.length=4");
    assert_true(params_of(m).beam.length == 4.0);
    assert_int_equal(params_of(m).elements, 30);
    /* a second file overrides too (the duplicate rule is per file) */
    assert_int_equal(rb_model_read_ini(m, path, &err), RB_OK);
    assert_true(params_of(m).beam.length == 2.0);
    rb_model_destroy(m);
    unlink(path);
}

/* ---- width / height ------------------------------------------------------------------------ */

static void test_width_height(void **state)
{
    (void)state;
    rb_model *m = new_model();
    expect_set_ok(m, "beam.width=2e-3"); /* height keeps Table 1's 0.10 */
    rb_params p = params_of(m);
    assert_close(p.beam.area, 2e-3 * 0.10, 1e-15);
    assert_close(p.beam.second_moment, 0.10 * 8e-9 / 12.0, 1e-15);
    expect_set_ok(m, "beam.height=0.05");
    p = params_of(m);
    assert_close(p.beam.area, 1e-4, 1e-15);
    assert_close(p.beam.second_moment, 0.05 * 8e-9 / 12.0, 1e-15);
    rb_model_destroy(m);

    m = new_model();
    expect_set_ok(m, "beam.height=0.2"); /* width keeps Table 1's 1e-3 */
    p = params_of(m);
    assert_close(p.beam.area, 2e-4, 1e-15);
    assert_close(p.beam.second_moment, 0.2 * 1e-9 / 12.0, 1e-15);
    rb_model_destroy(m);

    m = new_model(); /* area and I alone: used as given */
    expect_set_ok(m, "beam.area=3e-4");
    expect_set_ok(m, "beam.second_moment=1e-11");
    expect_set_ok(m, "beam.area=4e-4");
    p = params_of(m);
    assert_true(p.beam.area == 4e-4 && p.beam.second_moment == 1e-11);
    rb_model_destroy(m);
}

static void test_width_height_underflow(void **state)
{
    (void)state;
    rb_model *m = new_model();
    expect_set_ok(m, "beam.width=1e-200");
    expect_set_ok(m, "beam.height=1e-200");
    rb_params p;
    rb_error err;
    assert_int_equal(rb_model_params(m, &p, &err), RB_ERR_RANGE);
    assert_contains(err.message, "beam.width = 1e-200 and beam.height = 1e-200");
    assert_contains(err.message, "beam.area = 0");
    assert_int_equal(rb_model_params(NULL, &p, &err), RB_ERR_INVALID);
    rb_model_destroy(m);
}

static void test_conflicts(void **state)
{
    (void)state;
    rb_model *m = new_model();
    rb_error err;
    expect_set_ok(m, "beam.area=2e-4");
    rb_params before = params_of(m);
    assert_int_equal(rb_model_set(m, "beam.width=2e-3", &err), RB_ERR_INVALID);
    assert_string_equal(
        err.message, "--set 'beam.width=2e-3': beam.width = 2e-3: conflicts with beam.area set at "
                     "--set 'beam.area=2e-4'; give either beam.area and beam.second_moment, or "
                     "beam.width and beam.height");
    assert_int_equal(rb_model_set(m, "beam.height=0.2", &err), RB_ERR_INVALID);
    assert_contains(err.message, "beam.height = 0.2: conflicts with beam.area");
    rb_params after = params_of(m);
    assert_params_equal(&before, &after);
    rb_model_destroy(m);

    m = new_model();
    expect_set_ok(m, "beam.height=0.2");
    assert_int_equal(rb_model_set(m, "beam.second_moment=1e-12", &err), RB_ERR_INVALID);
    assert_contains(
        err.message,
        "beam.second_moment = 1e-12: conflicts with beam.height set at --set 'beam.height=0.2'");
    rb_model_destroy(m);

    expect_file_error(
        DATA("bad_conflict.ini"), 5, RB_ERR_INVALID,
        "beam.width = 2e-3: conflicts with beam.area set at " DATA("bad_conflict.ini") ":4",
        "beam.width and beam.height");

    /* file sets the sides, --set then gives the area */
    m = new_model();
    assert_int_equal(rb_model_read_ini(m, DATA("table1.ini"), &err), RB_OK);
    assert_int_equal(rb_model_set(m, "beam.area=1e-4", &err), RB_ERR_INVALID);
    assert_contains(err.message, "conflicts with beam.width set at " DATA("table1.ini") ":23");
    rb_model_destroy(m);
}

/* ---- model files: errors ------------------------------------------------------------------ */

static void test_file_errors(void **state)
{
    (void)state;
    expect_file_error(DATA("bad_unknown_key.ini"), 5, RB_ERR_UNKNOWN_KEY, "unknown key beam.densty",
                      "(did you mean beam.density?)");
    expect_file_error(DATA("bad_unknown_section.ini"), 4, RB_ERR_UNKNOWN_KEY,
                      "unknown section [bem]", "(did you mean [beam]?)");
    expect_file_error(DATA("bad_range.ini"), 6, RB_ERR_RANGE,
                      "bad_range.ini:6: beam.length = -1: out of range, accepted: > 0 (m)", NULL);
    expect_file_error(DATA("bad_syntax.ini"), 4, RB_ERR_PARSE, "syntax error", "'density 2700'");
    expect_file_error(DATA("bad_header.ini"), 3, RB_ERR_PARSE, "unterminated section header",
                      "'[beam'");
    expect_file_error(DATA("bad_number.ini"), 4, RB_ERR_INVALID,
                      "beam.length = 1.1x: not a number, accepted: > 0 (m)", NULL);
    expect_file_error(DATA("bad_integer.ini"), 4, RB_ERR_INVALID,
                      "mesh.elements = 2.5: not an integer, accepted: integer 1 .. 100000", NULL);
    expect_file_error(DATA("bad_no_section.ini"), 2, RB_ERR_PARSE,
                      "key 'length' before any [section] header", NULL);
    expect_file_error(DATA("bad_duplicate.ini"), 5, RB_ERR_INVALID, "duplicate key beam.length",
                      "already set at line 4");
    expect_file_error(DATA("bad_long_line.ini"), 3, RB_ERR_PARSE, "line too long", "at most 200");
}

static void test_file_missing(void **state)
{
    (void)state;
    expect_file_error(
        DATA("no_such_file.ini"), 0, RB_ERR_IO,
        "cannot open model file '" DATA("no_such_file.ini") "': No such file or directory", NULL);
    expect_file_error(ROTBEAM_TEST_DATA, 0, RB_ERR_IO,
                      "error reading model file '" ROTBEAM_TEST_DATA "'", NULL);
    rb_model *m = new_model();
    rb_error err;
    assert_int_equal(rb_model_read_ini(m, NULL, &err), RB_ERR_INVALID);
    assert_int_equal(rb_model_read_ini(NULL, DATA("table1.ini"), &err), RB_ERR_INVALID);
    rb_model_destroy(m);
}

/* Writes text to a temporary file, expects the error at `line` with the parts. */
static void expect_text_error(const char *text, size_t len, int line, rb_status status,
                              const char *part1, const char *part2)
{
    char path[64];
    write_temp(path, sizeof path, text, len);
    expect_file_error(path, line, status, part1, part2);
    unlink(path);
}
#define TEXT_ERROR(text, line, status, p1, p2) \
    expect_text_error(text, sizeof text - 1, line, status, p1, p2)

static void test_file_syntax_details(void **state)
{
    (void)state;
    TEXT_ERROR("[beam]\n= 2\n", 2, RB_ERR_PARSE, "missing key before '='", NULL);
    TEXT_ERROR("[beam] length = 2\n", 1, RB_ERR_PARSE, "unexpected text after section header",
               NULL);
    TEXT_ERROR("[]\n", 1, RB_ERR_UNKNOWN_KEY, "unknown section []",
               "known sections: beam, hub, mesh");
    TEXT_ERROR("[Beam]\n", 1, RB_ERR_UNKNOWN_KEY, "unknown section [Beam]", "did you mean [beam]?");
    TEXT_ERROR("[beam]\nlength = 2 # metres\n", 2, RB_ERR_INVALID,
               "beam.length = 2 # metres: not a number", NULL);
    TEXT_ERROR("[beam]\nlength = \n", 2, RB_ERR_INVALID, "beam.length: missing value", NULL);
    TEXT_ERROR("[beam]\nlength = ; nothing\n", 2, RB_ERR_INVALID, "missing value", NULL);
    TEXT_ERROR("[beam]\nlength = nan\n", 2, RB_ERR_RANGE, "beam.length = nan: not a finite number",
               NULL);
    TEXT_ERROR("[hub]\nradius = -1\n", 2, RB_ERR_RANGE,
               "hub.radius = -1: out of range, accepted: >= 0 (m)", NULL);
    TEXT_ERROR("[beam]\nlength = 2\n[hub]\nlength = 3\n", 4, RB_ERR_UNKNOWN_KEY,
               "unknown key hub.length", "did you mean beam.length?");
    TEXT_ERROR("[beam]\nlen\0gth = 2\n", 2, RB_ERR_PARSE, "NUL byte", NULL);
    /* the first error wins, later lines are not looked at */
    TEXT_ERROR("[beam]\nlength = -1\nfoo = 2\n", 2, RB_ERR_RANGE, "beam.length = -1", NULL);

    /* exactly 200 characters is fine, 201 is not */
    char text[512];
    int n = snprintf(text, sizeof text, "[beam]\nlength = 2 ;%*s\n", 200 - 12, "x");
    assert_int_equal(n, 7 + 200 + 1);
    char path[64];
    write_temp(path, sizeof path, text, (size_t)n);
    rb_model *m = new_model();
    rb_error err;
    rb_status s = rb_model_read_ini(m, path, &err);
    if (s != RB_OK)
        print_error("%s\n", err.message);
    assert_int_equal(s, RB_OK);
    rb_model_destroy(m);
    unlink(path);
    n = snprintf(text, sizeof text, "[beam]\nlength = 2 ;%*s\n", 201 - 12, "x");
    expect_text_error(text, (size_t)n, 2, RB_ERR_PARSE,
                      "line too long (201 characters, at most 200)", NULL);
}

/* Comments, indentation, CRLF, BOM, no final newline: all fine. */
static void test_file_layout(void **state)
{
    (void)state;
    const char text[] =
        "\xEF\xBB\xBF; comment\r\n# another comment\r\n\r\n  [ beam ]  ; header comment\r\n"
        "\tlength=2.5;no space before the comment\r\n    density   =   1000   \r\n"
        "[hub]\n[beam]\nwidth = 2e-3\n[mesh]\nelements = 7";
    char path[64];
    write_temp(path, sizeof path, text, sizeof text - 1);
    rb_model *m = new_model();
    rb_error err;
    rb_status s = rb_model_read_ini(m, path, &err);
    if (s != RB_OK)
        print_error("%s\n", err.message);
    assert_int_equal(s, RB_OK);
    rb_params p = params_of(m);
    assert_true(p.beam.length == 2.5);
    assert_true(p.beam.density == 1000.0);
    assert_close(p.beam.area, 2e-4, 1e-15);
    assert_int_equal(p.elements, 7);
    rb_model_destroy(m);
    unlink(path);

    /* an empty file changes nothing */
    write_temp(path, sizeof path, "", 0);
    m = new_model();
    assert_int_equal(rb_model_read_ini(m, path, &err), RB_OK);
    rb_params d;
    rb_params_default(&d);
    p = params_of(m);
    assert_params_equal(&p, &d);
    rb_model_destroy(m);
    unlink(path);
}

/* Reads text from a temporary file and expects success; returns the resulting parameters. */
static rb_params text_params(const char *text, size_t len)
{
    char path[64];
    write_temp(path, sizeof path, text, len);
    rb_model *m = new_model();
    rb_error err;
    rb_status s = rb_model_read_ini(m, path, &err);
    if (s != RB_OK)
        print_error("%s\n", err.message);
    assert_int_equal(s, RB_OK);
    rb_params p = params_of(m);
    rb_model_destroy(m);
    unlink(path);
    return p;
}

/* The lines Debian's inih build would read differently from the rules of docs/model-file.md. */
static void test_file_inih_differences(void **state)
{
    (void)state;
    /* an indented line is an ordinary line, never the continuation of the value above it */
    TEXT_ERROR("[beam]\nlength = 2\n  3\n", 3, RB_ERR_PARSE, "syntax error", "got '3'");
    TEXT_ERROR("[beam]\nlength = 2\n\tdensity = 0\n", 3, RB_ERR_RANGE, "beam.density = 0", NULL);
    /* ':' is no separator and ';' before '=' no comment: both are part of the (unknown) key */
    TEXT_ERROR("[beam]\nlength: 2\n", 2, RB_ERR_PARSE, "expected 'key = value'", "'length: 2'");
    TEXT_ERROR("[beam]\na:b = 2\n", 2, RB_ERR_UNKNOWN_KEY, "unknown key beam.a:b", NULL);
    TEXT_ERROR("[beam]\nx ;y = 2\n", 2, RB_ERR_UNKNOWN_KEY, "unknown key beam.x ;y", NULL);
    TEXT_ERROR("a:b = 2\n", 1, RB_ERR_PARSE, "key 'a:b' before any [section] header", NULL);
    TEXT_ERROR("[beam]\nlength = 1:2\n", 2, RB_ERR_INVALID, "beam.length = 1:2: not a number",
               NULL);
    /* ';' right after '=' starts a comment too, '=' inside the value is part of it */
    TEXT_ERROR("[beam]\nlength =; c\n", 2, RB_ERR_INVALID, "beam.length: missing value", NULL);
    TEXT_ERROR("[beam]\nlength = = 2\n", 2, RB_ERR_INVALID, "beam.length = = 2: not a number",
               NULL);
    /* an unknown section is reported even with no key after it, at the end of the file */
    TEXT_ERROR("[beam]\nlength = 2\n[bem]\n", 3, RB_ERR_UNKNOWN_KEY, "unknown section [bem]",
               "did you mean [beam]?");
    TEXT_ERROR("[beam]\nlength = 2\n[ bem ] ; c", 3, RB_ERR_UNKNOWN_KEY, "unknown section [bem]",
               NULL);
    /* a line without '=' is an error also as the last line without a newline, and it is the
     * first error that is reported, not a later one */
    TEXT_ERROR("[beam]\nlength 2", 2, RB_ERR_PARSE, "got 'length 2'", NULL);
    TEXT_ERROR("[beam]\r\n\r\n; c\r\ndensity 2700 ; c\r\nlength = -1\r\nfoo\r\n", 4, RB_ERR_PARSE,
               "got 'density 2700 ; c'", NULL);
    TEXT_ERROR("[beam]\n[mesh\nlength = -1\n", 2, RB_ERR_PARSE, "unterminated section header",
               NULL);
    /* a BOM only counts at the very start of the file */
    TEXT_ERROR("\xEF\xBB\xBF\xEF\xBB\xBF[beam]\n", 1, RB_ERR_PARSE, "syntax error", NULL);
    TEXT_ERROR("[beam]\n\xEF\xBB\xBFlength = 2\n", 2, RB_ERR_UNKNOWN_KEY, "unknown key beam.",
               NULL);

    /* lines of 199 and 200 characters (inih's own buffer holds 199) are read whole */
    char text[512];
    int n = snprintf(text, sizeof text, "[beam]\nlength = 2.5 ;%*s\n", 200 - 14, "x");
    assert_int_equal(n, 7 + 200 + 1);
    assert_true(text_params(text, (size_t)n).beam.length == 2.5);
    n = snprintf(text, sizeof text, "[beam]\n length = 2.5;%*s\n", 199 - 13, "x");
    assert_int_equal(n, 7 + 200 + 1); /* 199 characters after the indentation */
    assert_true(text_params(text, (size_t)n).beam.length == 2.5);
    n = snprintf(text, sizeof text, "[beam]\nlength = %0*d3\n", 200 - 10, 0); /* 000...03 */
    assert_int_equal(n, 7 + 200 + 1);
    assert_true(text_params(text, (size_t)n).beam.length == 3.0);
    n = snprintf(text, sizeof text, "[beam]\n;%*s\n[hub]\nradius = 0\n", 199, "x");
    assert_true(text_params(text, (size_t)n).hub.radius == 0.0);
    n = snprintf(text, sizeof text, "[beam]\nlength = 1.1x ;%*s\n", 200 - 15, "x");
    expect_text_error(text, (size_t)n, 2, RB_ERR_INVALID, "beam.length = 1.1x: not a number",
                      NULL);
    n = snprintf(text, sizeof text, "[beam]\nlength 2 ;%*s\n", 200 - 10, "x");
    expect_text_error(text, (size_t)n, 2, RB_ERR_PARSE, "syntax error: expected", NULL);
    n = snprintf(text, sizeof text, "[beam]\nlength = 2\nlength = 3 ;%*s\n", 200 - 12, "x");
    expect_text_error(text, (size_t)n, 3, RB_ERR_INVALID, "duplicate key beam.length",
                      "already set at line 2");
}

/* The reference in docs/ lists every key, and the examples/ copies read like the test data. */
static void test_docs_and_examples(void **state)
{
    (void)state;
    FILE *f = fopen(ROTBEAM_TEST_DATA "/../../docs/model-file.md", "r");
    assert_non_null(f);
    static char doc[65536];
    size_t n = fread(doc, 1, sizeof doc - 1, f);
    fclose(f);
    doc[n] = '\0';
    for (int i = 0; i < rb_model_key_count(); i++) {
        rb_key_info info;
        rb_model_key_info(i, &info);
        char row[128];
        snprintf(row, sizeof row, "| `%s.%s` | %s | %s |", info.section, info.key, info.unit,
                 info.range);
        assert_contains(doc, row);
    }
    const char *examples[] = {ROTBEAM_TEST_DATA "/../../examples/table1.ini",
                              ROTBEAM_TEST_DATA "/../../examples/kane.ini"};
    for (int i = 0; i < 2; i++) {
        rb_model *m = new_model();
        rb_error err;
        rb_status s = rb_model_read_ini(m, examples[i], &err);
        if (s != RB_OK)
            print_error("%s\n", err.message);
        assert_int_equal(s, RB_OK);
        rb_model_destroy(m);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_are_table1),
        cmocka_unit_test(test_time_scale_table1),
        cmocka_unit_test(test_table1_file_equals_defaults),
        cmocka_unit_test(test_kane_file),
        cmocka_unit_test(test_params_check),
        cmocka_unit_test(test_key_table),
        cmocka_unit_test(test_range_texts_match_numbers),
        cmocka_unit_test(test_every_key_settable),
        cmocka_unit_test(test_set_basic),
        cmocka_unit_test(test_set_range_message),
        cmocka_unit_test(test_set_errors),
        cmocka_unit_test(test_override_order),
        cmocka_unit_test(test_width_height),
        cmocka_unit_test(test_width_height_underflow),
        cmocka_unit_test(test_conflicts),
        cmocka_unit_test(test_file_errors),
        cmocka_unit_test(test_file_missing),
        cmocka_unit_test(test_file_syntax_details),
        cmocka_unit_test(test_file_layout),
        cmocka_unit_test(test_file_inih_differences),
        cmocka_unit_test(test_docs_and_examples),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
