/* rotbeam keys: the reference of the model-file keys, as a table. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"

static const char usage[] =
    "Usage: rotbeam keys\n"
    "\n"
    "Lists every key a model file may set, as SECTION.KEY with its unit, accepted range,\n"
    "built-in default (the paper's Table 1; '-' when the key has no default) and meaning.\n"
    "In a model file a key goes in its [SECTION]; on the command line it is given as\n"
    "--set SECTION.KEY=VALUE.\n"
    "\n"
    "Exit status: 0 done, 1 failed, 2 bad command line.\n";

static int run(int argc, char **argv);

const cli_command cli_cmd_keys = {"keys", run, "list the model-file keys with units, ranges and defaults",
                                  usage};

static const char *or_dash(const char *s) { return s && *s ? s : "-"; }

/* The default as written in a model file: the word of a boolean or choice, else the number. */
static void format_default(char *buf, size_t n, const rb_key_info *info)
{
    if (info->default_text)
        snprintf(buf, n, "%s", info->default_text);
    else if (isnan(info->default_value))
        snprintf(buf, n, "-");
    else
        snprintf(buf, n, "%.6g", info->default_value);
}

static int run(int argc, char **argv)
{
    int n = rb_model_key_count();
    int wkey = (int)strlen("KEY"), wunit = (int)strlen("UNIT"), wrange = (int)strlen("RANGE");
    int wdef = (int)strlen("DEFAULT"), wtype = (int)strlen("TYPE");
    char def[32];

    if (argc > 1) {
        if (strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "--help") == 0) {
            cli_print_usage(&cli_cmd_keys, stdout);
            return CLI_EXIT_OK;
        }
        if (argv[1][0] == '-' && argv[1][1])
            return cli_usage_error("keys", "unknown option '%s'", argv[1]);
        return cli_usage_error("keys", "unexpected argument '%s'", argv[1]);
    }

    /* Column widths from the contents. */
    for (int k = 0; k < n; k++) {
        rb_key_info info;
        int len;
        if (rb_model_key_info(k, &info) != RB_OK)
            return cli_fail("cannot read the description of model key %d", k + 1);
        len = (int)(strlen(or_dash(info.section)) + 1 + strlen(or_dash(info.key)));
        wkey = len > wkey ? len : wkey;
        len = (int)strlen(or_dash(info.unit));
        wunit = len > wunit ? len : wunit;
        len = (int)strlen(or_dash(info.range));
        wrange = len > wrange ? len : wrange;
        format_default(def, sizeof def, &info);
        len = (int)strlen(def);
        wdef = len > wdef ? len : wdef;
        len = (int)strlen(or_dash(info.type));
        wtype = len > wtype ? len : wtype;
    }

    printf("%-*s  %-*s  %-*s  %-*s  %-*s  %s\n", wkey, "KEY", wtype, "TYPE", wunit, "UNIT", wrange, "RANGE",
           wdef, "DEFAULT", "DESCRIPTION");
    for (int k = 0; k < n; k++) {
        rb_key_info info;
        char key[128];
        rb_model_key_info(k, &info);
        snprintf(key, sizeof key, "%s.%s", or_dash(info.section), or_dash(info.key));
        format_default(def, sizeof def, &info);
        printf("%-*s  %-*s  %-*s  %-*s  %-*s  %s\n", wkey, key, wtype, or_dash(info.type), wunit,
               or_dash(info.unit), wrange, or_dash(info.range), wdef, def, or_dash(info.doc));
    }
    if (fflush(stdout) != 0 || ferror(stdout))
        return cli_fail("cannot write to standard output");
    return CLI_EXIT_OK;
}
