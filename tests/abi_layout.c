/*
 * Prints the size of every structure of include/rotbeam.h that the Python package mirrors, and
 * the offset and size of each of its fields, as the C compiler lays them out:
 *     STRUCT sizeof
 *     STRUCT.field offset size
 * python/tests/test_abi.py compares them with the ctypes structures of python/rotbeam/_lib.py.
 */
#include <stddef.h>
#include <stdio.h>

#include "rotbeam.h"

#define S(T) printf("%s %zu\n", #T, sizeof(T))
#define F(T, f) printf("%s.%s %zu %zu\n", #T, #f, offsetof(T, f), sizeof(((T *)0)->f))

int main(void)
{
    S(rb_error); F(rb_error, status); F(rb_error, message);
    S(rb_beam_params); F(rb_beam_params, density); F(rb_beam_params, youngs_modulus);
    F(rb_beam_params, area); F(rb_beam_params, second_moment); F(rb_beam_params, length);
    S(rb_hub_params); F(rb_hub_params, inertia); F(rb_hub_params, radius);
    S(rb_params); F(rb_params, beam); F(rb_params, hub); F(rb_params, elements);
    F(rb_params, mesh_node); F(rb_params, damping_mass); F(rb_params, damping_stiffness);
    F(rb_params, tip); F(rb_params, mesh_at_stations);
    F(rb_params, sections);
    S(rb_tip_params); F(rb_tip_params, mass); F(rb_tip_params, inertia);
    S(rb_section_table); F(rb_section_table, n); F(rb_section_table, station);
    F(rb_section_table, mass); F(rb_section_table, ei_inplane); F(rb_section_table, ei_flapwise);
    F(rb_section_table, ea); F(rb_section_table, rotary_inertia);
    S(rb_key_info); F(rb_key_info, section); F(rb_key_info, key); F(rb_key_info, unit);
    F(rb_key_info, range); F(rb_key_info, doc); F(rb_key_info, default_value);
    F(rb_key_info, type); F(rb_key_info, choices); F(rb_key_info, default_text);
    S(rb_modal_options); F(rb_modal_options, hub); F(rb_modal_options, plane);
    F(rb_modal_options, model); F(rb_modal_options, count);
    S(rb_mode_point); F(rb_mode_point, speed); F(rb_mode_point, mode); F(rb_mode_point, omega);
    F(rb_mode_point, branch); F(rb_mode_point, mac); F(rb_mode_point, ambiguous);
    F(rb_mode_point, field); F(rb_mode_point, axial_fraction);
    S(rb_control_options); F(rb_control_options, ppf_enabled); F(rb_control_options, ppf_gain);
    F(rb_control_options, ppf_damping); F(rb_control_options, ppf_frequency);
    F(rb_control_options, ppf_patch_length); F(rb_control_options, mef_enabled);
    F(rb_control_options, mef_g1); F(rb_control_options, mef_g2); F(rb_control_options, mef_g3);
    F(rb_control_options, sample_time); F(rb_control_options, delay);
    S(rb_sim_options); F(rb_sim_options, model); F(rb_sim_options, profile);
    F(rb_sim_options, speed); F(rb_sim_options, spinup_time); F(rb_sim_options, torque);
    F(rb_sim_options, torque_t); F(rb_sim_options, torque_v); F(rb_sim_options, torque_n);
    F(rb_sim_options, tip_deflection); F(rb_sim_options, rtol); F(rb_sim_options, atol);
    F(rb_sim_options, duration); F(rb_sim_options, step); F(rb_sim_options, max_steps);
    F(rb_sim_options, control); F(rb_sim_options, method);
    S(rb_analysis_options); F(rb_analysis_options, model); F(rb_analysis_options, speed);
    F(rb_analysis_options, hub); F(rb_analysis_options, control);
    S(rb_sample); F(rb_sample, t); F(rb_sample, tip_deflection); F(rb_sample, tip_axial);
    F(rb_sample, hub_angle); F(rb_sample, hub_speed); F(rb_sample, hub_acceleration);
    F(rb_sample, hub_torque); F(rb_sample, root_shear); F(rb_sample, root_moment);
    F(rb_sample, energy); F(rb_sample, angular_momentum); F(rb_sample, ppf_moment);
    F(rb_sample, filter_state); F(rb_sample, mef_torque); F(rb_sample, root_torque);
    S(rb_sim_stats); F(rb_sim_stats, steps); F(rb_sim_stats, residual_evals);
    F(rb_sim_stats, jacobian_evals); F(rb_sim_stats, newton_iters);
    F(rb_sim_stats, newton_fails); F(rb_sim_stats, error_test_fails); F(rb_sim_stats, t_reached);
    F(rb_sim_stats, factorizations); F(rb_sim_stats, wall_ms); F(rb_sim_stats, stop_reason);
    F(rb_sim_stats, stop_detail);
    S(rb_eigenvalue); F(rb_eigenvalue, re); F(rb_eigenvalue, im); F(rb_eigenvalue, frequency);
    F(rb_eigenvalue, damping_ratio); F(rb_eigenvalue, rigid);
    S(rb_tune_speed_eval); F(rb_tune_speed_eval, speed); F(rb_tune_speed_eval, damping);
    F(rb_tune_speed_eval, decay); F(rb_tune_speed_eval, frequency); F(rb_tune_speed_eval, modes);
    F(rb_tune_speed_eval, max_ratio); F(rb_tune_speed_eval, verdict);
    S(rb_tune_eval); F(rb_tune_eval, objective); F(rb_tune_eval, constraint);
    F(rb_tune_eval, verdict);
    S(rb_tune_result); F(rb_tune_result, gains); F(rb_tune_result, objective);
    F(rb_tune_result, verdict); F(rb_tune_result, feasible); F(rb_tune_result, start);
    F(rb_tune_result, evaluations); F(rb_tune_result, nlopt_result);
    F(rb_tune_result, nlopt_result_name);
    S(rb_crossing); F(rb_crossing, speed); F(rb_crossing, omega); F(rb_crossing, mode);
    F(rb_crossing, branch); F(rb_crossing, harmonic); F(rb_crossing, ambiguous);
    S(rb_mode_poly); F(rb_mode_poly, coeff); F(rb_mode_poly, omega); F(rb_mode_poly, rms);
    F(rb_mode_poly, max_error);
    S(rb_elastodyn_shapes); F(rb_elastodyn_shapes, flap1); F(rb_elastodyn_shapes, flap2);
    F(rb_elastodyn_shapes, edge1);
    printf("RB_ERROR_MESSAGE_SIZE %d\nRB_TUNE_MAX_GAINS %d\nRB_POLY_TERMS %d\n", RB_ERROR_MESSAGE_SIZE,
           RB_TUNE_MAX_GAINS, RB_POLY_TERMS);
    return 0;
}
