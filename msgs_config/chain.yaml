# 4-bar torsional-spring chain (fishtail_twin/core/chain/model.py). SI units.
# Defaults derived in docs/chain_defaults.md (fishtail_twin/core/chain/defaults.py):
#   stiffness: beam theory k_i = E h t_i^3 / (12 L_i), t_i = mid-bar thickness of the taper;
#   damping: structural only, stiffness-proportional, 5 % of critical in the first mode in air;
#   torque: chamber end-wall force x lever arm, c_i = e h t_i^2 / 8 with effectiveness
#   e = 0.0260, sized for a +-2.5 cm fin-tip swing at 300 kPa, 1 Hz in water: first with a
#   strip-theory water model (e = 0.0198), then rescaled x 1.3148 so that the coupled
#   panel-method twin meets it (fishtail_twin/core/chain/sizing.py).
# `fishtail-twin calibrate` replaces stiffness and torque from FE tables.
# rated_pressure_pa: the torque is linear and was sized at the pump's rated 300 kPa.
/fishtail/dynamics:
  ros__parameters:
    n_joints: 4
    stiffness_nm_per_rad: [1.288, 0.7576, 0.3974, 0.1744]
    damping_nms_per_rad: [0.004433, 0.002607, 0.001367, 0.0006002]
    torque_poly_order: 1
    torque_poly_coeffs: [8.698e-08, 6.106e-08, 3.971e-08, 2.293e-08]
    rated_pressure_pa: 300000.0
    dt_s: 0.02
    integrator: generalized_alpha
    rho_infinity: 0.8
