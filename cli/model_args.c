/* Model file + --set list -> rb_params and rb_sim_options (see model_args.h). */
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model_args.h"

rb_status model_args_load(model_args *m, const char *path, const char *const *sets, int nsets,
                          rb_error *err)
{
    rb_status st;

    memset(m, 0, sizeof *m);
    if ((st = rb_model_create(&m->model, err)) != RB_OK)
        return st;
    if (path && (st = rb_model_read_ini(m->model, path, err)) != RB_OK)
        goto fail;
    for (int s = 0; s < nsets; s++)
        if ((st = rb_model_set(m->model, sets[s], err)) != RB_OK)
            goto fail;
    if ((st = rb_model_params(m->model, &m->params, err)) != RB_OK)
        goto fail;
    if ((st = rb_model_sim_options(m->model, &m->options, err)) != RB_OK)
        goto fail;
    rb_sim_options_analysis(&m->options, &m->analysis);
    const char *table = rb_model_properties_path(m->model);
    if (table && !realpath(table, m->properties_path)) /* read a moment ago: it exists */
        snprintf(m->properties_path, sizeof m->properties_path, "%s", table);
    return RB_OK;

fail:
    model_args_release(m);
    return st;
}

void model_args_release(model_args *m)
{
    rb_model_destroy(m->model);
    memset(m, 0, sizeof *m);
}

int model_args_check_set(const char *assignment)
{
    const char *eq = strchr(assignment, '='), *dot = strchr(assignment, '.');
    if (!eq || !dot || dot > eq || dot == assignment || dot + 1 == eq)
        return -1;
    return 0;
}

const char *model_args_type_name(rb_dyn_model type)
{
    switch (type) {
    case RB_MODEL_FULL:
        return "full";
    case RB_MODEL_SIMPLIFIED:
        return "simplified";
    case RB_MODEL_LINEAR:
        return "linear";
    }
    return "unknown";
}

rb_status model_args_modal_model(const rb_model *model, rb_dyn_model *out, rb_error *err)
{
    rb_sim_options o;
    rb_status st = rb_model_sim_options(model, &o, err);
    if (st == RB_OK)
        *out = o.model;
    return st;
}
