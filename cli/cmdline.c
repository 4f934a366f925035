/* The command line the commands share (see cmdline.h). */
#include <stdlib.h>
#include <string.h>

#include "args.h"
#include "cmdline.h"
#include "model_args.h"

/* Appends value to list; the first value makes room for all argc arguments. */
static int push(cmdline_list *list, int argc, const char *value)
{
    if (!list->item && !(list->item = malloc((size_t)argc * sizeof *list->item)))
        return cli_fail("out of memory");
    list->item[list->n++] = value;
    return -1;
}

int cmdline_option_error(const cli_command *command, const char *arg, int matched)
{
    if (matched < 0)
        return cli_usage_error(command->name, "option %s needs a value", arg);
    return cli_usage_error(command->name, "unknown option '%s'", arg);
}

int cmdline_match(const cli_command *command, int argc, char **argv, int *i,
                  const cmdline_option *options, int n)
{
    const char *arg = argv[*i], *value = NULL;

    if (strcmp(arg, "-h") == 0 || strcmp(arg, "--help") == 0) {
        cli_print_usage(command, stdout);
        return CLI_EXIT_OK;
    }
    for (int k = 0; k < n; k++) {
        const cmdline_option *o = &options[k];
        int m;

        if (o->flag) {
            if (strcmp(arg, o->name) != 0)
                continue;
            *o->flag = 1;
            return -1;
        }
        if ((m = args_match(argc, argv, i, o->name, &value)) == 0)
            continue;
        if (m < 0)
            return cmdline_option_error(command, arg, m);
        if (o->list)
            return push(o->list, argc, value);
        *o->value = value;
        return -1;
    }
    return CMDLINE_UNKNOWN;
}

int cmdline_next(cmdline *c, int argc, char **argv, int *i, const cmdline_option *options,
                 int n)
{
    const char *arg = argv[*i], *value = NULL;
    int m;

    if (c->options_done || arg[0] != '-' || arg[1] == '\0') {
        if (c->model_path)
            return cli_usage_error(c->command->name,
                                   "only one model file may be given ('%s', then '%s')",
                                   c->model_path, arg);
        c->model_path = arg;
        return -1;
    }
    if (strcmp(arg, "--") == 0) {
        c->options_done = 1;
        return -1;
    }
    if ((m = args_match(argc, argv, i, "--set", &value)) < 0)
        return cmdline_option_error(c->command, arg, m);
    if (m > 0)
        return push(&c->sets, argc, value);
    return cmdline_match(c->command, argc, argv, i, options, n);
}

int cmdline_parse(cmdline *c, const cli_command *command, int argc, char **argv,
                  const cmdline_option *options, int n)
{
    c->command = command;
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i];
        int rc = cmdline_next(c, argc, argv, &i, options, n);
        if (rc == CMDLINE_UNKNOWN)
            return cmdline_option_error(command, arg, 0);
        if (rc != -1)
            return rc;
    }
    return -1;
}

int cmdline_check_sets(const cmdline *c, const char *example)
{
    for (int s = 0; s < c->sets.n; s++)
        if (model_args_check_set(c->sets.item[s]) != 0)
            return cli_usage_error(c->command->name,
                                   "invalid value '%s' for --set: expected SECTION.KEY=VALUE, "
                                   "e.g. %s",
                                   c->sets.item[s], example);
    return -1;
}

void cmdline_free(cmdline *c)
{
    free(c->sets.item);
    c->sets.item = NULL;
    c->sets.n = 0;
}
