"""Unsteady 3D source-doublet panel method (Katz & Plotkin) with a free doublet wake.

Pipeline (capytaine's Problem -> Solver -> Result shape): ``geometry`` (closed meshes:
test bodies and the fish, deformed by the link kinematics) -> ``solver`` (``PanelSolver
.solve(StepInput, WakeState) -> HydroResult``) -> ``fish`` (``FishHydro.step(kin) ->
HydroLoads``, the :class:`~.loads.HydroModel` the twin uses). Numerical kernels are in
``_kernels`` (numba) with NumPy references in ``reference``; ``validation`` holds the
analytic and published comparison cases behind ``fishtail-twin validate``.
"""
