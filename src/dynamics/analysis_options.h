/*
 * The options of the linear analyses (rb_analysis_options, internal side): the checks of the
 * controllers shared with rb_sim_options_check, and the one translation of an operating point
 * into the options of the dynamics (rb_dyn, rb_linear), whose run settings are then the fixed
 * defaults and never read by an analysis.
 */
#ifndef RB_DYNAMICS_ANALYSIS_OPTIONS_H
#define RB_DYNAMICS_ANALYSIS_OPTIONS_H

#include "rotbeam.h"

/** The checks of the ppf, mef and control keys (messages name the keys). */
rb_status rb_control_options_check(const rb_control_options *c, rb_error *err);

/** Checks a (rb_analysis_options_check, except that a delay of an ideal controller, which no
    analysis uses, is not refused: the analyses took it so before), then the dynamics' options
    of its operating point:
    rb_sim_options_default with a's model, speed, controllers and a constant profile (hub
    prescribed) or a torque profile without torque (hub free). */
rb_status rb_analysis_sim_options(const rb_analysis_options *a, rb_sim_options *o, rb_error *err);

#endif
