# FE-calibrated chain (docs/chain_defaults.md)
/fishtail/dynamics:
  ros__parameters:
    n_joints: 4
    stiffness_nm_per_rad:
    - 2.157
    - 0.9107
    - 0.5282
    - 0.2919
    damping_nms_per_rad:
    - 0.006223
    - 0.002627
    - 0.001524
    - 0.000842
    torque_poly_order: 3
    torque_poly_coeffs:
    - 3.11e-07
    - 4.61e-12
    - 2.685e-17
    - 3.163e-07
    - -7.762e-13
    - 6.318e-17
    - 2.449e-08
    - 4.927e-13
    - 2.989e-17
    - -1.271e-07
    - -1.276e-13
    - 1.403e-17
    rated_pressure_pa: 125000.0
    dt_s: 0.02
    integrator: generalized_alpha
    rho_infinity: 0.8
