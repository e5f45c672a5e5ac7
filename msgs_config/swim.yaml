# Free swimming (fishtail-twin swim; fishtail_twin/core/swim/, docs/free_swimming.md).
# The fish moves in the horizontal plane: surge x, sway y and yaw psi of the fore body
# (world frame), plus the tail's joints. Its mass and inertia: robot.yaml fore_body_*.
# Viscous drag (potential flow has none), body frame, SI:
#   surge: F_x = -1/2 rho S_wet (1 + k) C_F(Re) |u| u, Re = |u| L / nu, with S_wet the
#          wetted area (0.0716 m^2) and L the length (0.42 m) of the default fish;
#   sway and yaw (cross-flow principle, Allen & Perkins, NACA Report 1048, 1951):
#          f_y(x) = -1/2 rho C_D h(x) |v + r x| (v + r x) per unit length, over the
#          lateral profile h(x) (0.0281 m^2), and its moment about the body origin.
/fishtail/dynamics:
  ros__parameters:
    # free rigid-body DOFs: any of surge (world x), sway (world y), yaw (heading); a DOF
    # left out is held at 0 (surge alone: the self-propelled fish on a straight track)
    body_dofs: [surge, sway, yaw]
    # surge speed at t = 0, m/s (0: from rest; a start near the cruising speed reaches
    # the steady state sooner)
    initial_speed_m_s: 0.0
    # self-propulsion test: the surge is held at initial_speed_m_s (towed, as by a towing
    # tank's carriage) until this time, s, and then let go; sway and yaw (if free) are
    # free throughout. 0: free from the start. Started near the cruising speed and let go
    # after the start-up cycles, the fish settles in a few cycles instead of tens
    release_time_s: 0.0
    # blasius: laminar flat plate, C_F = 1.328 / sqrt(Re) (Blasius 1908; Schlichting &
    #   Gersten, Boundary-Layer Theory), the regime of this fish: Re = 4e4 at 0.1 m/s,
    #   1.3e5 at 0.3 m/s, below the flat plate's transition near 5e5;
    # ittc57: C_F = 0.075 / (log10 Re - 2)^2, the ITTC 1957 model-ship correlation line
    #   (a fully turbulent boundary layer, e.g. a tripped model)
    friction_law: blasius
    # flat-plate laws do not hold at very low Re (the boundary layer is as thick as the
    # body); below this Re, C_F keeps its value here (drag then ~ u^2; 1e3 = 2.4 mm/s)
    friction_min_reynolds: 1000.0
    # 1 + k = 1 + 1.5 (d/l)^1.5 + 7 (d/l)^3 for streamlined bodies (Hoerner, Fluid-Dynamic
    # Drag, 1965, ch. 6) with d = sqrt(0.07 x 0.10) m the largest section's equivalent
    # diameter and l = 0.42 m: 1.19 (hoerner_form_factor() in core/swim/body.py; a test
    # checks it against the geometry)
    form_factor: 1.19
    # circular cylinder in subcritical cross flow, C_D = 1.2 (Hoerner 1965, ch. 3; the
    # sections' cross-flow Re = |v| h / nu is below 1e4 here); no finite-length correction
    cross_flow_drag_coefficient: 1.2
    # divergence guards: a run stops with an error naming the quantity and the time
    max_speed_m_s: 5.0
    max_yaw_rate_rad_s: 30.0
