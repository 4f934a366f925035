/* rotbeam version: the tool's and the library's version. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

static const char usage[] =
    "Usage: rotbeam version\n"
    "\n"
    "Prints the version of rotbeam (also: rotbeam --version). When the tool runs against a\n"
    "shared library of another version, both are shown.\n";

static int run(int argc, char **argv)
{
    const char *lib = rb_version();
    if (argc > 1) {
        if (strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "--help") == 0) {
            cli_print_usage(&cli_cmd_version, stdout);
            return CLI_EXIT_OK;
        }
        return cli_usage_error("version", "unexpected argument '%s'", argv[1]);
    }
    if (strcmp(lib, ROTBEAM_VERSION_STRING) == 0)
        printf("rotbeam %s\n", lib);
    else
        printf("rotbeam %s (library %s)\n", ROTBEAM_VERSION_STRING, lib);
    return fflush(stdout) == 0 ? CLI_EXIT_OK : cli_fail("cannot write to standard output");
}

const cli_command cli_cmd_version = {"version", run, "print the version", usage};
