/* The outputs of one command, committed together (see outputs.h). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "module.h"
#include "outputs.h"
#include "table_out.h"

#define PARTIAL_SUFFIX ".partial"

void outputs_init(outputs *o, const char *command)
{
    memset(o, 0, sizeof *o);
    o->command = command;
}

void outputs_input(outputs *o, const char *what, const char *path)
{
    if (path && o->ninputs < OUTPUTS_MAX) {
        o->input_what[o->ninputs] = what;
        o->input[o->ninputs++] = path;
    }
}

void outputs_input_sets(outputs *o, const char *const *sets, int n)
{
    static const char key[] = "motion.torque_file";
    for (int k = 0; k < n && o->nowned < OUTPUTS_MAX && o->ninputs < OUTPUTS_MAX; k++) {
        const char *s = sets[k], *eq = strchr(s, '=');
        size_t len;
        while (*s == ' ' || *s == '\t')
            s++;
        if (!eq || strncmp(s, key, sizeof key - 1) != 0)
            continue;
        for (const char *c = s + sizeof key - 1; c < eq; c++)
            if (*c != ' ' && *c != '\t')
                goto next; /* another key */
        for (s = eq + 1; *s == ' ' || *s == '\t'; s++)
            ;
        len = strlen(s);
        while (len && (s[len - 1] == ' ' || s[len - 1] == '\t'))
            len--;
        if (len && (o->owned[o->nowned] = strndup(s, len)))
            outputs_input(o, "the torque table", o->owned[o->nowned++]);
    next:;
    }
}

/* Records a copy of path (NULL: none) as the input `what`. */
static void input_copy(outputs *o, const char *what, const char *path)
{
    if (path && o->nowned < OUTPUTS_MAX && o->ninputs < OUTPUTS_MAX && (o->owned[o->nowned] = strdup(path)))
        outputs_input(o, what, o->owned[o->nowned++]);
}

void outputs_input_tables(outputs *o, const rb_model *m)
{
    input_copy(o, "the torque table", rb_model_torque_path(m));
    input_copy(o, "the property table", rb_model_properties_path(m));
}

/* The mistake of an output that is already something else of the command, or 0. */
static int conflict(const outputs *o, const atomic_file *f, const char *option, const char *path)
{
    for (int k = 0; k < o->ninputs; k++)
        if (atomic_file_is(f, o->input[k]))
            return cli_usage_error(o->command,
                                   "%s '%s' is %s '%s': an input is never overwritten", option,
                                   path, o->input_what[k], o->input[k]);
    for (int k = 0; k < o->n; k++)
        if (o->item[k].file && atomic_file_same(f, o->item[k].file))
            return cli_usage_error(o->command, "%s '%s' and %s '%s' are the same file", option,
                                   path, o->item[k].option, atomic_file_path(o->item[k].file));
    return 0;
}

atomic_file *outputs_open(outputs *o, const char *option, const char *path, const char *partial,
                          int *rc)
{
    char why[4608];
    atomic_file *f;

    if (o->n >= OUTPUTS_MAX) {
        *rc = cli_fail("too many outputs");
        return NULL;
    }
    /* a .mat file is written by a module (module.h): one that is missing fails before the work */
    if (table_is_mat(path) && !module_symbol("rotbeam-mat", "mat_write", "MAT output (libmatio)", why, sizeof why)) {
        *rc = cli_fail("%s", why);
        return NULL;
    }
    if (!(f = atomic_file_open(path, why, sizeof why))) {
        *rc = cli_fail("%s", why);
        return NULL;
    }
    if ((*rc = conflict(o, f, option, path)) != 0) {
        atomic_file_abort(f);
        return NULL;
    }
    o->item[o->n].file = f;
    o->item[o->n].option = option;
    o->item[o->n].partial = NULL;
    if (partial && atomic_file_replaces(f) && !(o->item[o->n].partial = strdup(partial))) {
        atomic_file_abort(f);
        *rc = cli_fail("out of memory");
        return NULL;
    }
    o->n++;
    return f;
}

/* Finishes the outputs that are (replace = 1) or are not (0) files replaced on commit. */
static int finish_all(outputs *o, int replace)
{
    char why[512];
    for (int k = 0; k < o->n; k++) {
        atomic_file *f = o->item[k].file;
        if (f && atomic_file_replaces(f) == replace && atomic_file_finish(f, why, sizeof why) != 0)
            return cli_fail("%s", why);
    }
    return 0;
}

int outputs_commit(outputs *o)
{
    char why[512];
    int rc = 0;

    /* Files first (nothing visible yet), then the streams, which cannot be taken back. */
    if ((rc = finish_all(o, 1)) != 0 || (rc = finish_all(o, 0)) != 0) {
        outputs_abort(o);
        return rc;
    }
    for (int k = 0; k < o->n; k++) {
        atomic_file *f = o->item[k].file;
        o->item[k].file = NULL;
        if (f && atomic_file_publish(f, why, sizeof why) != 0 && !rc)
            rc = cli_fail("%s", why);
        else if (f && o->item[k].partial)
            (void)unlink(o->item[k].partial); /* a stale one of an earlier run */
    }
    outputs_abort(o);
    return rc;
}

int outputs_keep_partial(outputs *o, char *where, size_t wheresz)
{
    char why[512];
    int kept = 0;
    size_t len = strlen(where);
    for (int k = 0; k < o->n; k++) {
        atomic_file *f = o->item[k].file;
        const char *name = o->item[k].partial;
        if (!f || !name)
            continue;
        o->item[k].file = NULL;
        if (atomic_file_keep_as(f, name, why, sizeof why) == 0)
            snprintf(where + len, wheresz - len, "%s%s", kept++ ? ", " : "partial results in ",
                     name);
        else
            snprintf(where + len, wheresz - len, "%sthe partial results were lost: %s",
                     len ? "; " : "", why);
        len = strlen(where);
    }
    outputs_abort(o);
    return kept;
}

void outputs_forget(outputs *o, const atomic_file *f)
{
    for (int k = 0; k < o->n; k++)
        if (o->item[k].file == f)
            o->item[k].file = NULL;
}

void outputs_abort(outputs *o)
{
    for (int k = 0; k < o->n; k++) {
        atomic_file_abort(o->item[k].file);
        o->item[k].file = NULL;
        free(o->item[k].partial);
        o->item[k].partial = NULL;
    }
    o->n = 0;
    for (int k = 0; k < o->nowned; k++)
        free(o->owned[k]);
    o->nowned = 0;
    o->ninputs = 0;
}

char *outputs_partial_name(const char *path, int keep_extension)
{
    const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
    size_t len = strlen(path), stem = len;
    char *name = malloc(len + sizeof PARTIAL_SUFFIX);
    if (keep_extension && dot && (!slash || dot > slash + 1))
        stem = (size_t)(dot - path);
    if (name)
        snprintf(name, len + sizeof PARTIAL_SUFFIX, "%.*s%s%s", (int)stem, path, PARTIAL_SUFFIX,
                 path + stem);
    return name;
}
