"""The nonlinear finite-element stage (NGSolve): geometry -> hyperelastic tail -> the
chain's tip-force and pressure tables. Pure numerics, no rclpy.

Modules, along the pipeline: :mod:`~fishtail_twin.fe.geometry` (OCC solid and mesh),
:mod:`~fishtail_twin.fe.model` (energies and loads), :mod:`~fishtail_twin.fe.solve` (load
stepping and Newton), :mod:`~fishtail_twin.fe.reduction` (joint angles),
:mod:`~fishtail_twin.fe.tables` (the CSV tables), :mod:`~fishtail_twin.fe.modes`,
:mod:`~fishtail_twin.fe.validation`, :mod:`~fishtail_twin.fe.plots`. The model is described
in ``docs/fe_model.md``.
"""
