/* A state-space plant as a command's outputs (see plant_out.h). */
#include "plant_out.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "csv.h"
#include "table_out.h"

static const char *const matrix_names[4] = {"A.csv", "B.csv", "C.csv", "D.csv"};

int plant_out_open(plant_out *po, job *j, const char *option, const char *target, const char *extra)
{
    size_t n = strlen(target);
    int rc = -1;

    memset(po, 0, sizeof *po);
    if ((po->mat = table_is_mat(target)))
        return (po->file[0] = job_open(j, option, target, NULL, &rc)) ? -1 : rc;
    if ((rc = job_dir(j, target)) >= 0)
        return rc;
    for (int k = 0; k < 5 && rc < 0; k++) {
        const char *name = k < 4 ? matrix_names[k] : extra;
        char *path = name ? malloc(n + strlen(name) + 2) : NULL;
        if (!name)
            break;
        if (!path)
            return cli_fail("out of memory");
        snprintf(path, n + strlen(name) + 2, "%s%s%s", target, n > 0 && target[n - 1] == '/' ? "" : "/", name);
        if ((po->file[k] = job_open(j, option, path, NULL, &rc)))
            rc = -1;
        free(path);
    }
    return rc;
}

/* One matrix, row-major rows x cols, as plain CSV. A failed write shows in ferror(out). */
static void write_matrix(FILE *out, const double *a, int rows, int cols)
{
    char buf[CSV_DOUBLE_SIZE];
    for (int i = 0; i < rows; i++) {
        for (int k = 0; k < cols; k++) {
            if (k > 0)
                putc(',', out);
            fputs(csv_double(buf, a[(size_t)i * cols + k] + 0.0), out);
        }
        putc('\n', out);
    }
}

/* The seven variables of the MAT file. */
static int write_mat(atomic_file *f, const rb_plant *pl)
{
    int nx, nu, ny, rc = CLI_EXIT_FAILURE;
    char why[512];
    rb_plant_size(pl, &nx, &nu, &ny);
    const char **sn = malloc((size_t)nx * sizeof *sn), *in[8], *on[8];
    if (!sn || nu > 8 || ny > 8) {
        free(sn);
        return cli_fail("out of memory");
    }
    for (int i = 0; i < nx; i++) sn[i] = rb_plant_state_name(pl, i);
    for (int i = 0; i < nu; i++) in[i] = rb_plant_input_name(i);
    for (int i = 0; i < ny; i++) on[i] = rb_plant_output_name(i);
    const mat_var v[7] = {
        {"A", nx, nx, rb_plant_matrix(pl, 'A'), NULL}, {"B", nx, nu, rb_plant_matrix(pl, 'B'), NULL},
        {"C", ny, nx, rb_plant_matrix(pl, 'C'), NULL}, {"D", ny, nu, rb_plant_matrix(pl, 'D'), NULL},
        {"state_names", nx, 1, NULL, sn},            {"input_names", nu, 1, NULL, in},
        {"output_names", ny, 1, NULL, on},
    };
    if (mat_write(atomic_file_temp_path(f), v, 7, why, sizeof why) != 0)
        cli_fail("%s", why);
    else
        rc = 0;
    free(sn);
    return rc;
}

int plant_out_write(const plant_out *po, const rb_plant *pl)
{
    static const char which[4] = {'A', 'B', 'C', 'D'};
    int nx, nu, ny;

    if (po->mat)
        return write_mat(po->file[0], pl);
    rb_plant_size(pl, &nx, &nu, &ny);
    const int rows[4] = {nx, nx, ny, ny}, cols[4] = {nx, nu, nx, nu};
    for (int k = 0; k < 4; k++)
        write_matrix(atomic_file_stream(po->file[k]), rb_plant_matrix(pl, which[k]), rows[k], cols[k]);
    return 0;
}
