/* csv.h — number formatting for the CSV files the tool writes. */
#ifndef ROTBEAM_CLI_CSV_H
#define ROTBEAM_CLI_CSV_H

/** Room for any double formatted by csv_double. */
#define CSV_DOUBLE_SIZE 32

/**
 * The shortest of %.15g, %.16g and %.17g that reads back as exactly x: full precision without
 * binary noise (0.3 prints as "0.3", not "0.29999999999999999"). "nan", "inf", "-inf" for
 * non-finite values. Returns buf.
 */
const char *csv_double(char buf[CSV_DOUBLE_SIZE], double x);

#endif
