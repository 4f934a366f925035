/* The study of rotbeam paper (rb_paper): its state, shared by the files of its steps. */
#ifndef RB_STUDY_PAPER_INTERNAL_H
#define RB_STUDY_PAPER_INTERNAL_H

#include "rotbeam.h"

typedef struct paper_slot {
    rb_paper_case c;
    double *tip; /* [m] at t = r step, r < cap; NaN where there is none */
    long cap;
} paper_slot;

struct rb_paper {
    rb_params p;
    rb_paper_options o;
    paper_slot slot[RB_PAPER_MAX_SPEEDS][RB_PAPER_KINDS];
    rb_paper_speed_result sr[RB_PAPER_MAX_SPEEDS];
    int analysed[RB_PAPER_MAX_SPEEDS], tuned[RB_PAPER_MAX_SPEEDS];
    int have_freq;
    /* [hub][0: rest, 1 + is][mode]: freq_elements and the runs' mesh */
    double w[2][RB_PAPER_MAX_SPEEDS + 1][RB_PAPER_MAX_MODES];
    double w_sim[2][RB_PAPER_MAX_SPEEDS + 1][RB_PAPER_MAX_MODES];
    rb_progress_fn cancel; /* rb_paper_set_cancel (NULL: none) */
    void *cancel_user;
};

/* The simulation options of case k at speed is, with MEF gain g3 (the MEF cases). */
void rb_paper_case_options(const rb_paper *s, int is, rb_paper_kind k, double g3, rb_sim_options *so);

#endif
