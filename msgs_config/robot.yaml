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
    # RTV 25 (Shore 25A): Gent's relation E = 0.0981 (56 + 7.62336 S) / (0.137505 (254 - 2.54 S))
    # MPa (A. N. Gent, Trans. Inst. Rubber Ind. 34 (1958) 46) gives 0.92 MPa at S = 25.
    silicone_youngs_modulus_pa: 920000.0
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
    # Inside of the tail for the FE stage (fishtail_twin/fe/, docs/fe_model.md). Dimensions
    # are the default robot's design choices; materials cite their source.
    tail_structure:
      chambers_per_side: 4
      chamber_length_m: 0.01
      chamber_inner_wall_m: 0.0015
      chamber_outer_wall_m: 0.002
      chamber_cap_m: 0.004
      channel_width_m: 0.0015
      channel_height_m: 0.003
      # PET film (polyester) sheet as strain-limiting layer: E = 2.8-4.1 GPa, nu = 0.37-0.44
      # (M. F. Ashby, Materials Selection in Mechanical Design, 4th ed. 2011, Table A-3/A-4).
      neutral_layer_thickness_m: 0.0002
      neutral_layer_youngs_modulus_pa: 3.0e+9
      neutral_layer_poisson_ratio: 0.4
      # Filled silicone rubbers are nearly incompressible: bulk/shear ~ 1e3-1e4 (Treloar,
      # The Physics of Rubber Elasticity, 3rd ed. 1975, ch. 1); 0.499 gives K/mu = 500.
      silicone_poisson_ratio: 0.499
