# The soak's sweep (sourced by bench/soak.sh and bench/sweep_memory.sh): a short planar-
# finger run, one per controller gain. planar_sweep_yaml ROOT RUNS DURATION_S prints it.
planar_sweep_yaml() {
  cat <<YAML
hand:
  urdf: $1/model/hands/planar_finger.urdf
initial:
  q_deg: {j1: 45, j2: 60}
controller:
  kind: joint_ct
  omega_n_rad_per_s: 20
  time_constant_s: 0.02
  targets_deg: {j1: 15, j2: 30}
integrator: {name: rk-merson, accuracy: 1.0e-6}
duration_s: $3
sample_interval_s: 0.001
output: {plots: false}
sweep:
  parameters:
    - path: controller.omega_n_rad_per_s
      range: {from: 10, to: 60, num: $2}
YAML
}
