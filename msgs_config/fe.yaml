# Numerical settings of the finite-element stage (`fishtail-twin fe`, fishtail_twin/fe/).
# Geometry and materials come from robot.yaml. Mesh study behind the default mesh size:
# docs/fe_mesh_study.md.
/fishtail/fe:
  ros__parameters:
    mesh_size_m: 0.008
    mesh_grading: 0.8
    element_order: 2
    tip_force_max_n: 0.5
    tip_force_levels: 8
    # The pressure table's top, and so the rated pressure of the chain calibrated from it:
    # the default tail's chamber walls balloon (Newton fails, a limit point) at 132.8 kPa on
    # the default mesh (docs/fe_model.md), so it is rated to 125 kPa, not the pump's 300 kPa.
    pressure_max_pa: 125000.0
    pressure_levels: 10         # rows every 12.5 kPa
    load_increments_per_level: 1
    max_step_halvings: 3
    newton_tolerance: 1.0e-5
    newton_max_iterations: 15
    rigid_fin_stiffness_factor: 1000.0
    modes_count: 8
    threads: 2
