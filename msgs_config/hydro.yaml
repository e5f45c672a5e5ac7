# Unsteady source-doublet panel method with a free doublet wake.
/fishtail/hydro:
  ros__parameters:
    model: panel              # panel (3D panel method) | standin (strip-theory stand-in, core/hydro/standin.py)
    free_stream_speed_m_s: 0.0
    body_panels_axial: 10
    body_panels_around: 12
    tail_panels_per_link: 2
    fin_panels_chordwise: 4
    fin_panels_spanwise: 6
    far_field_ratio: 5.0
    free_wake: true
    wake_max_rows: 60
    vortex_core_alpha: 1.25643
    vortex_core_a1: 1.0e-4
    vortex_core_initial_radius_m: 0.002
