/*
 * model_args.h — the one way every command turns "MODEL.ini (optional) + --set list (in order)"
 * into the library's plain parameters and simulation options.
 *
 *     model_args m;
 *     rb_error err = {RB_OK, ""};
 *     rb_status st = model_args_load(&m, path, sets, nsets, &err);
 *     if (st != RB_OK)
 *         return cli_fail_lib(st, &err);
 *     ... use m.params and m.options ...
 *     model_args_release(&m);
 *
 * m.options.torque_t / torque_v point into m.model (the table of motion.torque_file): keep m
 * until the options are no longer used, then release it. Nothing here prints.
 */
#ifndef ROTBEAM_CLI_MODEL_ARGS_H
#define ROTBEAM_CLI_MODEL_ARGS_H

#include "rotbeam.h"

typedef struct model_args {
    rb_model *model;        /**< owns the torque table the options point into */
    rb_params params;       /**< rb_model_params */
    rb_sim_options options; /**< rb_model_sim_options */
    rb_analysis_options analysis; /**< rb_sim_options_analysis of options: what the analyses take */
    char properties_path[4096]; /**< absolute path of the beam.properties table ("" without one) */
} model_args;

/**
 * The built-in defaults, then the file at `path` (NULL: none), then each of sets[0..nsets-1]
 * ("SECTION.KEY=VALUE") in order; resolved into m->params and m->options. On failure returns
 * the status with err naming the file, line or --set and the key, and leaves m released (safe
 * to pass to model_args_release).
 */
rb_status model_args_load(model_args *m, const char *path, const char *const *sets, int nsets,
                          rb_error *err);

/** Destroys the model (the options' torque table goes with it) and clears m. */
void model_args_release(model_args *m);

/**
 * The one rule for natural frequencies (modes, sweep's omega metrics): the modal model is the
 * model.type of the model (full, simplified or linear; default full), the same rb_dyn_model.
 * The model.type that `model` holds (RB_OK, or the options' error).
 */
rb_status model_args_modal_model(const rb_model *model, rb_dyn_model *out, rb_error *err);

/** "full", "simplified", "linear": the model.type word of a model. */
const char *model_args_type_name(rb_dyn_model type);

/**
 * 0 if `assignment` has the shape SECTION.KEY=VALUE (a non-empty section, a dot, a non-empty
 * key, then '='), -1 otherwise. The key and value themselves are checked by the model.
 */
int model_args_check_set(const char *assignment);

#endif
