# Calibrated by `fishtail-twin calibrate` from out/fe/tip_force.csv and out/fe/pressure.csv.
# Largest joint-angle error over both tables: 0.00233 rad.
# Rated to 125000 Pa, the pressure table's top (rated_pressure_pa): `simulate` refuses a larger amplitude, and the torque is held there beyond it.
# Damping: 0.05 of critical in the first in-air mode, stiffness-proportional on the fitted springs.
# dt_s, integrator and rho_infinity are kept from the config used.
/fishtail/dynamics:
  ros__parameters:
    n_joints: 4
    stiffness_nm_per_rad:
    - 2.157436227891108
    - 0.9106633274783331
    - 0.5281739444315533
    - 0.29191239573152106
    damping_nms_per_rad:
    - 0.006223295343335804
    - 0.0026268803554774854
    - 0.0015235594945326434
    - 0.0008420443809798049
    torque_poly_order: 3
    torque_poly_coeffs:
    - 3.110384135989598e-07
    - 4.609632525676776e-12
    - 2.684807732770683e-17
    - 3.16286620520203e-07
    - -7.761911031534492e-13
    - 6.317874599128826e-17
    - 2.449355862498766e-08
    - 4.926543559751306e-13
    - 2.9889659741752655e-17
    - -1.2713934163117126e-07
    - -1.2763743633792623e-13
    - 1.402770469570177e-17
    rated_pressure_pa: 125000.0
    dt_s: 0.02
    integrator: generalized_alpha
    rho_infinity: 0.8
