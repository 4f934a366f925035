/* csv.h — number formatting for the CSV files the tool writes. */
#ifndef ROTBEAM_CLI_CSV_H
#define ROTBEAM_CLI_CSV_H
#include <stdio.h>

/** Room for any double formatted by csv_double. */
#define CSV_DOUBLE_SIZE 32

/**
 * The shortest decimal text that reads back as exactly x (of those, the one nearest to x):
 * full precision without binary noise (0.3 prints as "0.3", not "0.29999999999999999"), in
 * printf's %g layout at 15, 16 or 17 digits (%.15g whenever 15 digits or fewer suffice; a
 * subnormal number at its own digits). "nan", "inf", "-inf" for non-finite values. Much
 * cheaper (measured) than trying %.15g ... %.17g with strtod (see csv.c). Returns buf.
 */
const char *csv_double(char buf[CSV_DOUBLE_SIZE], double x);

/** Most values csv_write_row takes. */
#define CSV_ROW_MAX 64
/**
 * One CSV row: the n values (1 <= n <= CSV_ROW_MAX) as csv_double writes them (-0 as 0),
 * comma-separated, and a newline, with one fwrite. 0, or -1 when n is out of range or the
 * write failed (errno from the stream).
 */
int csv_write_row(FILE *out, const double *x, int n);

#endif
