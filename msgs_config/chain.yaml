# 4-bar torsional-spring chain. Provisional values: see fishtail_twin/core/chain.py
# (derivation of the defaults) until calibrated.
/fishtail/dynamics:
  ros__parameters:
    n_joints: 4
    stiffness_nm_per_rad: [1.288, 0.758, 0.397, 0.174]
    damping_nms_per_rad: [0.01, 0.006, 0.003, 0.0015]
    torque_poly_order: 1
    torque_poly_coeffs: [2.0e-7, 1.2e-7, 0.6e-7, 0.3e-7]
    dt_s: 0.02
    integrator: generalized_alpha
    rho_infinity: 0.8
