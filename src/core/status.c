/* Status names and texts (generated from RB_STATUS_LIST), version, rb_error helpers. */
#include <stdarg.h>
#include <stdio.h>

#include "core/error.h"
#include "rotbeam.h"

const char *rb_version(void) { return ROTBEAM_VERSION_STRING; }

const char *rb_status_name(rb_status s)
{
    switch (s) {
#define RB_STATUS_NAME_(name, value, text) \
    case name:                             \
        return #name;
        RB_STATUS_LIST(RB_STATUS_NAME_)
#undef RB_STATUS_NAME_
    }
    return "RB_UNKNOWN_STATUS";
}

const char *rb_status_text(rb_status s)
{
    switch (s) {
#define RB_STATUS_TEXT_(name, value, text) \
    case name:                             \
        return text;
        RB_STATUS_LIST(RB_STATUS_TEXT_)
#undef RB_STATUS_TEXT_
    }
    return "unknown status";
}

rb_status rb_error_set(rb_error *err, rb_status status, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
        err->status = status;
    }
    return status;
}

void rb_error_clear(rb_error *err)
{
    if (err) {
        err->status = RB_OK;
        err->message[0] = '\0';
    }
}
