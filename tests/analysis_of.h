/*
 * Tests that describe a case by rb_sim_options (as a model file does) hand its operating point
 * to the analyses with ANALYSIS(&o): a pointer to rb_sim_options_analysis(&o), alive until the
 * end of the enclosing block.
 */
#ifndef ROTBEAM_TESTS_ANALYSIS_OF_H
#define ROTBEAM_TESTS_ANALYSIS_OF_H

#include "rotbeam.h"

static inline rb_analysis_options analysis_of(const rb_sim_options *o)
{
    rb_analysis_options a;
    rb_sim_options_analysis(o, &a);
    return a;
}

#define ANALYSIS(o) ((const rb_analysis_options[1]){analysis_of(o)})

#endif
