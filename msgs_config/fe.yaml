# Numerical settings of the finite-element stage (`fishtail-twin fe`, fishtail_twin/fe/).
# Geometry and materials come from robot.yaml; the pressure table runs up to pump.yaml's
# rated_pressure_pa. Mesh study behind the default mesh size: docs/fe_model.md.
/fishtail/fe:
  ros__parameters:
    mesh_size_m: 0.008
    mesh_grading: 0.8
    element_order: 2
    tip_force_max_n: 0.5
    tip_force_levels: 8
    # fine steps: the table stops where Newton fails (docs/fe_model.md: chamber ballooning)
    pressure_levels: 24
    load_increments_per_level: 1
    max_step_halvings: 3
    newton_tolerance: 1.0e-5
    newton_max_iterations: 15
    rigid_fin_stiffness_factor: 1000.0
    modes_count: 8
    threads: 2
