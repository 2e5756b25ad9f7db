// Kind `trajectory` (the default): a hand under a joint or Cartesian controller
// (computed torque, IK, task space, Jacobian transpose), optionally against
// objects through explicit contact points; the Barrett paper's experiments.
// Columns beyond the common ones: <joint>_qdes_rad, <joint>_tau_Nm,
// saturated_dofs (with a controller), <finger>_tip_{x,y,z}_m per fingertip
// link, <finger>_tipdes_{x,y,z}_m (Cartesian controllers), <contact>_depth_m
// and <contact>_fn_N per contact pair. Metrics: experiments/metrics.h.
#pragma once

namespace handsim {

class ExperimentKind;
const ExperimentKind& trajectoryKind();

}  // namespace handsim
