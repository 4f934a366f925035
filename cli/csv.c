/* Number formatting for CSV output (see csv.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "csv.h"

const char *csv_double(char buf[CSV_DOUBLE_SIZE], double x)
{
    if (!isfinite(x)) {
        snprintf(buf, CSV_DOUBLE_SIZE, "%s", isnan(x) ? "nan" : x > 0 ? "inf" : "-inf");
        return buf;
    }
    for (int digits = 15; digits <= 17; digits++) {
        snprintf(buf, CSV_DOUBLE_SIZE, "%.*g", digits, x);
        if (strtod(buf, NULL) == x)
            break;
    }
    return buf;
}
