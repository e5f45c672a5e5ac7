# Geometry and materials of the default fish: our choice, as the paper gives no dimension
# drawing (derived quantities: docs/chain_defaults.md). SI units throughout.
# Body frame: origin at the first tail joint, +x toward the nose (thrust), +y left, +z up.
/**:
  ros__parameters:
    fore_body_length_m: 0.25
    fore_body_width_m: 0.07
    fore_body_height_m: 0.10
    n_links: 4
    link_length_m: [0.03, 0.03, 0.03, 0.03]
    tail_height_m: 0.05
    tail_thickness_root_m: 0.025
    tail_thickness_tip_m: 0.01
    fin_chord_m: 0.05
    fin_span_m: 0.07
    fin_thickness_m: 0.002
    # the thick tail's tip section fairs into the (zero-thickness) fin sheet over this
    # length, part of fin_chord_m (a modelling choice: the real junction is a step)
    fin_root_fairing_length_m: 0.015
    silicone_density_kg_m3: 1100.0
    silicone_youngs_modulus_pa: 750000.0
    water_density_kg_m3: 1000.0
    water_kinematic_viscosity_m2_s: 1.0e-6
    # The rigid fore body as a free body (fishtail-twin swim). Defaults: the whole fish
    # neutrally buoyant (total mass = the 0.9012 kg of water its 901.2 cm^3 displace, from
    # the section profiles, not the coarse panel mesh), the tail keeping the chain's
    # 0.1232 kg, the fore body the rest at uniform density: neutral_fore_body() in
    # fishtail_twin/core/swim/body.py, checked by tests/core/swim/test_body.py.
    fore_body_mass_kg: 0.77800
    fore_body_com_x_m: 0.14123
    fore_body_inertia_kg_m2: 0.0025960
