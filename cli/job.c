/* The run step every command shares (see job.h). */
#include "job.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

int job_start(job *j, const char *command, const cmdline *c, int load_model)
{
    rb_error err = {RB_OK, ""};
    rb_status st;

    memset(j, 0, sizeof *j);
    j->command = command;
    outputs_init(&j->out, command);
    outputs_input(&j->out, "the model file", c->model_path);
    outputs_input_sets(&j->out, c->sets.item, c->sets.n);
    if (!load_model)
        return -1;
    if ((st = model_args_load(&j->m, c->model_path, c->sets.item, c->sets.n, &err)) != RB_OK)
        return cli_fail_lib(st, &err);
    j->loaded = 1;
    outputs_input_tables(&j->out, j->m.model);
    return -1;
}

void job_inputs_of(job *j, const rb_model *m) { outputs_input_tables(&j->out, m); }

atomic_file *job_open(job *j, const char *option, const char *path, const char *partial, int *rc)
{
    return outputs_open(&j->out, option, path, partial, rc);
}

int job_dir(job *j, const char *dir)
{
    char why[4608];

    if (j->made.path)
        return cli_fail("one output directory per command");
    if (make_dirs(dir, &j->made, why, sizeof why) != 0)
        return cli_fail("%s", why);
    return -1;
}

int job_commit(job *j)
{
    if (outputs_commit(&j->out) != 0)
        return CLI_EXIT_FAILURE;
    return cli_flush_stdout();
}

int job_end(job *j, int rc)
{
    if (rc < 0)
        rc = CLI_EXIT_OK;
    outputs_abort(&j->out);
    release_dirs(&j->made, rc != CLI_EXIT_OK);
    if (j->loaded)
        model_args_release(&j->m);
    j->loaded = 0;
    return rc;
}

rb_status job_load_with(model_args *m, const cmdline *c, const char *assignment, rb_error *err)
{
    const char **sets = malloc((size_t)(c->sets.n + 1) * sizeof *sets);
    rb_status st;

    if (!sets) {
        memset(m, 0, sizeof *m);
        err->status = RB_ERR_NOMEM;
        snprintf(err->message, sizeof err->message, "out of memory");
        return RB_ERR_NOMEM;
    }
    for (int k = 0; k < c->sets.n; k++)
        sets[k] = c->sets.item[k];
    sets[c->sets.n] = assignment;
    st = model_args_load(m, c->model_path, sets, c->sets.n + (assignment != NULL), err);
    free(sets);
    return st;
}

rb_status job_params_with(const cmdline *c, const char *assignment, rb_params *p, rb_sim_options *o,
                          rb_error *err)
{
    model_args m;
    rb_status st = job_load_with(&m, c, assignment, err);
    if (st != RB_OK)
        return st;
    *p = m.params;
    *o = m.options;
    o->torque_t = o->torque_v = NULL; /* the table belongs to m; a linearisation does not use it */
    o->torque_n = 0;
    model_args_release(&m);
    return RB_OK;
}

int job_inputs_at(job *j, const cmdline *c, const char *assignment)
{
    rb_error err = {RB_OK, ""};
    model_args m;
    rb_status st = job_load_with(&m, c, assignment, &err);
    if (st != RB_OK)
        return cli_fail_lib(st, &err);
    outputs_input_tables(&j->out, m.model);
    model_args_release(&m);
    return -1;
}
