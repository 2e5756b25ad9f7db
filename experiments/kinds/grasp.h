// Kind `grasp`: auto-grasp of one object (GraspIt!'s auto-grasp with the
// BarrettHand breakaway clutch, control/auto_grasp.h), contacts sampled on the
// links' URDF collision primitives (contact_points), friction per link-object
// pair from the material table (contact/friction_table.h) or the object's mu,
// and the grasp evaluated as it evolves (contact/grasp_wrench_space.h).
// Own section `grasp:` {materials {table, links_default, links}, friction
// (table | object), auto_grasp {velocity_deg_per_s, kp_Nm_per_rad,
// kd_Nms_per_rad, torque_limit_Nm, grip_torque_Nm, breakaway,
// breakaway_torque_Nm, reverse_at_s}, grip_force, validate, cone_edges,
// sample_volume, quality_tolerance}; the pregrasp posture is
// initial.q_deg. Columns beyond the common ones: <motor>_qref_rad,
// <motor>_tau_Nm, <motor>_stopped, <follower>_engaged. Files: grasp.csv
// (quality vs time), contacts.csv (active contacts per sample, object frame),
// quality.json (final grasp), gws_force.json / gws_torque.json and
// gws_force_worst.json / gws_torque_worst.json (GWS slices; plots/gws_figures.py
// draws them), validation.csv (grasp.validate: the six hold tests). Metrics:
// force_closure, epsilon, volume, min_facet_margin, num_contacts, links_in_contact,
// breakaways, first_breakaway_s; with grasp.grip_force its errors and force split;
// with grasp.validate success, directions_passed(_bench), max_displacement_mm,
// max_rotation_deg, initial_penetration_mm; with contact_model.hand_hand the
// hand-hand contacts at the end. Needs root finding (integrator cvode).
#pragma once

namespace handsim {

class ExperimentKind;
const ExperimentKind& graspKind();

}  // namespace handsim
