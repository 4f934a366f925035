/* plot_csv.c — the requested columns of a CSV file with a header (see plot_csv.h). */
#define _POSIX_C_SOURCE 200809L
#include "plot_csv.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

typedef struct reader {
    FILE *f;
    const char *path;
    char *buf;
    size_t cap;
    long line;
    long long bytes;
    char **field; /* the fields of the current line (pointers into buf) */
    int nfield, capfield;
} reader;

static int open_file(reader *r, const char *path, char *err, size_t errsz)
{
    memset(r, 0, sizeof *r);
    r->path = path;
    r->f = fopen(path, "r");
    if (!r->f) return snprintf(err, errsz, "%s: cannot open: %s", path, strerror(errno)), -1;
    struct stat st;
    if (fstat(fileno(r->f), &st) != 0 || !S_ISREG(st.st_mode))
        return snprintf(err, errsz, "%s: not a regular file (a CSV file is expected)", path), -1;
    if (st.st_size > PLOT_CSV_MAX_BYTES)
        return snprintf(err, errsz, "%s: %lld bytes: larger than the limit of %lld", path, (long long)st.st_size,
                        PLOT_CSV_MAX_BYTES),
               -1;
    return 0;
}

/* The next line that is neither blank nor a comment, without its line end: 1; end of file: 0;
   -1 with the reason in err. */
static int next_line(reader *r, char *err, size_t errsz)
{
    for (;;) {
        errno = 0;
        const ssize_t n = getline(&r->buf, &r->cap, r->f);
        if (n < 0) {
            if (ferror(r->f) || errno == ENOMEM)
                return snprintf(err, errsz, "%s: read error: %s", r->path, strerror(errno ? errno : EIO)), -1;
            return 0;
        }
        r->line++;
        r->bytes += n;
        if (n > PLOT_CSV_MAX_LINE)
            return snprintf(err, errsz, "%s:%ld: line longer than %d characters", r->path, r->line, PLOT_CSV_MAX_LINE),
                   -1;
        if (memchr(r->buf, '\0', (size_t)n))
            return snprintf(err, errsz, "%s:%ld: not a CSV file (binary data: a NUL byte)", r->path, r->line), -1;
        size_t len = (size_t)n;
        while (len > 0 && (r->buf[len - 1] == '\n' || r->buf[len - 1] == '\r')) r->buf[--len] = '\0';
        char *s = r->buf;
        if (r->line == 1 && strncmp(s, "\xef\xbb\xbf", 3) == 0) memmove(s, s + 3, strlen(s + 3) + 1);
        while (*s == ' ' || *s == '\t') s++;
        if (*s && *s != '#') return 1;
    }
}

/* Blanks and one pair of double quotes around a field removed, in place. */
static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t') s++;
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t')) s[--n] = '\0';
    if (n >= 2 && s[0] == '"' && s[n - 1] == '"') {
        s[n - 1] = '\0';
        s++;
    }
    return s;
}

/* Splits the current line at the commas. 0, or -1 when out of memory. */
static int split(reader *r)
{
    r->nfield = 0;
    char *s = r->buf;
    for (;;) {
        if (r->nfield == r->capfield) {
            const int cap = r->capfield ? 2 * r->capfield : 16;
            char **p = realloc(r->field, (size_t)cap * sizeof *p);
            if (!p) return -1;
            r->field = p;
            r->capfield = cap;
        }
        char *comma = strchr(s, ',');
        if (comma) *comma = '\0';
        r->field[r->nfield++] = trim(s);
        if (!comma) return 0;
        s = comma + 1;
    }
}

/* The columns of the header, listed into err after "no column 'NAME'". */
static void missing_column(const reader *r, const char *name, char *err, size_t errsz)
{
    int k = snprintf(err, errsz, "%s:%ld: no column '%s' (the columns are:", r->path, r->line, name);
    for (int j = 0; j < r->nfield && k >= 0 && (size_t)k < errsz; j++)
        k += snprintf(err + k, errsz - (size_t)k, "%s %s", j ? "," : "", r->field[j]);
    if (k >= 0 && (size_t)k < errsz) snprintf(err + k, errsz - (size_t)k, ")");
}

static int header(reader *r, char *err, size_t errsz)
{
    const int got = next_line(r, err, errsz);
    if (got < 0) return -1;
    if (got == 0) return snprintf(err, errsz, "%s: no header line (the file is empty)", r->path), -1;
    if (split(r) != 0) return snprintf(err, errsz, "out of memory"), -1;
    char *end;
    strtod(r->field[0], &end);
    if (end != r->field[0] && *end == '\0')
        return snprintf(err, errsz, "%s:%ld: no header line: the first line holds numbers ('%s'); a header of column "
                        "names is needed", r->path, r->line, r->field[0]), -1;
    return 0;
}

/* Columns renamed when every name got its unit (docs/columns.md): either name finds the column,
   in old files and new ones, for a while (a note in `rotbeam plot --help`). */
static const char *const renamed[][2] = {
    {"t", "t_s"}, {"tip_deflection", "tip_deflection_m"}, {"tip_axial", "tip_axial_m"},
    {"hub_angle", "hub_angle_rad"}, {"hub_speed", "hub_speed_rad_s"}, {"hub_acceleration", "hub_acceleration_rad_s2"},
    {"hub_torque", "hub_torque_n_m"}, {"root_shear", "root_shear_n"}, {"root_moment", "root_moment_n_m"},
    {"energy", "energy_j"}, {"angular_momentum", "angular_momentum_kg_m2_s"}, {"ppf_moment", "ppf_moment_n_m"},
    {"filter_state", "filter_state_rad"}, {"mef_torque", "mef_torque_n_m"}, {"re", "re_per_s"}, {"im", "im_per_s"}};

static const char *other_name(const char *name)
{
    for (size_t k = 0; k < sizeof renamed / sizeof renamed[0]; k++)
        for (int side = 0; side < 2; side++)
            if (strcmp(name, renamed[k][side]) == 0) return renamed[k][1 - side];
    return NULL;
}

static int column_of(const reader *r, const char *name)
{
    for (int j = 0; j < r->nfield; j++)
        if (strcmp(r->field[j], name) == 0) return j;
    return -1;
}

/* The columns of the header that are asked for (names[c] NULL: the first). */
static int find_columns(reader *r, const char *const *names, int n, int *index, char *err, size_t errsz)
{
    for (int c = 0; c < n; c++) {
        index[c] = names[c] ? column_of(r, names[c]) : 0;
        if (index[c] < 0 && other_name(names[c])) index[c] = column_of(r, other_name(names[c]));
        if (index[c] < 0) return missing_column(r, names[c], err, errsz), -1;
    }
    return 0;
}

/* One cell: a number, or a gap (empty, nan). */
static int cell(const reader *r, const char *text, const char *name, double *out, char *err, size_t errsz)
{
    if (!*text || strcmp(text, "nan") == 0 || strcmp(text, "NaN") == 0) return *out = NAN, 0;
    char *end;
    errno = 0;
    const double v = strtod(text, &end);
    if (end == text || *end || !isfinite(v) || strncmp(text, "0x", 2) == 0 || strncmp(text, "0X", 2) == 0)
        return snprintf(err, errsz, "%s:%ld: column '%s': '%s' is not a number", r->path, r->line, name, text), -1;
    *out = v;
    return 0;
}

static int rows(reader *r, int nheader, const char *const *names, int n, const int *index, plot_csv *out, char *err,
                size_t errsz)
{
    int cap = 0, got;
    while ((got = next_line(r, err, errsz)) > 0) {
        if (split(r) != 0) return snprintf(err, errsz, "out of memory"), -1;
        if (r->nfield != nheader)
            return snprintf(err, errsz, "%s:%ld: %d fields, the header has %d", r->path, r->line, r->nfield, nheader), -1;
        if (out->rows == cap) {
            cap = cap ? 2 * cap : 256;
            double *p = realloc(out->v, (size_t)cap * (size_t)n * sizeof *p);
            if (!p) return snprintf(err, errsz, "out of memory (%d rows of %s)", out->rows, r->path), -1;
            out->v = p;
        }
        for (int c = 0; c < n; c++)
            if (cell(r, r->field[index[c]], names[c] ? names[c] : out->first_name, &out->v[(size_t)out->rows * n + c], err, errsz) != 0) return -1;
        out->rows++;
    }
    if (got < 0) return -1;
    if (out->rows == 0) return snprintf(err, errsz, "%s: no rows after the header", r->path), -1;
    return 0;
}

int plot_csv_read(const char *path, const char *const *names, int n, plot_csv *out, char *err, size_t errsz)
{
    memset(out, 0, sizeof *out);
    if (n < 1 || n > PLOT_CSV_MAX_COLUMNS) return snprintf(err, errsz, "%d columns requested", n), -1;
    reader r;
    int index[PLOT_CSV_MAX_COLUMNS];
    int rc = open_file(&r, path, err, errsz);
    if (rc == 0) rc = header(&r, err, errsz);
    if (rc == 0) rc = find_columns(&r, names, n, index, err, errsz);
    if (rc == 0) snprintf(out->first_name, sizeof out->first_name, "%s", r.field[0]);
    out->ncols = n;
    if (rc == 0) rc = rows(&r, r.nfield, names, n, index, out, err, errsz);
    if (r.f) fclose(r.f);
    free(r.buf);
    free(r.field);
    if (rc != 0) plot_csv_free(out);
    return rc;
}

void plot_csv_free(plot_csv *c)
{
    free(c->v);
    memset(c, 0, sizeof *c);
}
