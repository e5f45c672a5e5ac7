# Unsteady source-doublet panel method with a free doublet wake.
/fishtail/hydro:
  ros__parameters:
    model: panel              # panel (3D panel method) | standin (strip-theory stand-in, core/hydro/standin.py)
    free_stream_speed_m_s: 0.0
    body_panels_axial: 6
    tail_panels_per_link: 2
    # closed-body panels along the fin's root fairing (robot.yaml fin_root_fairing_length_m)
    fin_root_panels: 3
    # the caudal fin is a zero-thickness vortex-ring lattice (Chebyshev/Lan placement);
    # every body section has 2 x fin_panels_spanwise + 4 panels around
    fin_panels_chordwise: 12
    fin_panels_spanwise: 4
    far_field_ratio: 5.0
    free_wake: true
    # age of the newest wake line in steps (older lines sit at their midpoint ages):
    # zeta(1/2, 3/2)^-2, which cancels the sqrt(dt) and dt terms of the near-wake error of
    # the shed circulation (docs/shed_vortex_placement.md)
    shed_fraction: 0.24529
    # 30 rows = 0.6 beat cycles at dt = 0.02 s: step cost 10 ms vs 18 ms at 60 rows; cycle-2
    # mean thrust +0.9 %, side-force amplitude -6.6 % vs the whole wake (BENCHMARKS.md)
    wake_max_rows: 30
    # the oldest 5 rows fade out linearly (weight (30 - r) / 6) instead of vanishing in one
    # step: in still water the oldest rows are still next to the fin, and an abrupt drop
    # kicked dmu/dt (thrust spikes 17 mN from t = 0.6 s on vs 3 mN faded; mean thrust and
    # 1f side-force harmonic within 0.5 %; docs/mesh_convergence_notes.md)
    wake_fade_rows: 5
    vortex_core_alpha: 1.25643
    vortex_core_a1: 1.0e-4
    # about 1/3 of a fin panel: with 2 mm the free wake of a +-8 cm tail beat diverged in
    # cycle 12; with 4 or 6 mm it ran 20 cycles (mean thrust within 0.5 %; BENCHMARKS.md)
    vortex_core_initial_radius_m: 0.004
    # the free wake of a tail beating in still water passes close to the thin fin; its
    # potential jump at the fin's collocation points is smoothed over this layer (0: none;
    # without it the default fish diverged in cycle 10, with 5 mm it ran 20 cycles stably,
    # mean thrust within 2 % of the 10 mm value; BENCHMARKS.md)
    wake_body_smoothing_m: 0.005
    # 1 thread: on 2 cores shared with the other twin nodes, numba's OpenMP threads spin
    # and starve multi-threaded BLAS (measured 3-6 ms per step at 1 thread against
    # 4-100 ms at 2 on the Ptera-matched wing, BENCHMARKS.md). Raise it on a dedicated box.
    threads: 1
