/* Plain physical parameters: Table 1 defaults, range check, time scale (all from keys.h). */
#include <math.h>

#include "core/error.h"
#include "model/keys.h"
#include "rotbeam.h"

void rb_params_default(rb_params *p)
{
    if (!p)
        return;
    rb_model_values v;
    rb_key_defaults(&v);
    *p = v.params;
}

/* Checks one stored value against its key's range; the message has no origin prefix. */
static rb_status check_key(const rb_key_def *k, const rb_model_values *v, rb_error *err)
{
    double x = rb_key_value(k, v);
    const char *what = isfinite(x) ? "out of range" : "not a finite number";
    if (isfinite(x) && rb_key_in_range(k, x))
        return RB_OK;
    char accepted[128];
    rb_key_accepted(k, accepted, sizeof accepted);
    return rb_error_set(err, RB_ERR_RANGE, "%s.%s = %g: %s, accepted: %s", k->section, k->key, x,
                        what, accepted);
}

rb_status rb_params_check(const rb_params *p, rb_error *err)
{
    if (!p)
        return rb_error_set(err, RB_ERR_INVALID, "rb_params_check: params is NULL");
    rb_model_values v;
    rb_key_defaults(&v);
    v.params = *p;
    for (int i = 0; i < RB_KEY_COUNT; i++) {
        const rb_key_def *k = rb_key_get((rb_key_id)i);
        if (!k->in_params)
            continue;
        rb_status s = check_key(k, &v, err);
        if (s != RB_OK)
            return s;
    }
    rb_error_clear(err);
    return RB_OK;
}

double rb_params_time_scale(const rb_params *p)
{
    if (!p)
        return NAN;
    const rb_beam_params *b = &p->beam;
    double L2 = b->length * b->length;
    return sqrt(b->density * b->area * L2 * L2 / (b->youngs_modulus * b->second_moment));
}
