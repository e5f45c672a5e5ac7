"""The twin meets its robot: recordings of it, ``compare``, ``fit`` and the follow mode's
residuals (docs/robot.md).

* :mod:`.recording`: a bag's measured channels (the robot's or the twin's sensors), by
  sensor, on a common time axis;
* :mod:`.predict`: the twin re-run on a recording's input, as Dask-ready specs;
* :mod:`.compare`: two recordings (or a recording and the twin) aligned: RMS and peak
  error and phase lag per channel;
* :mod:`.fit`: ``scipy.optimize.least_squares`` of config keys to a recording, its
  Jacobian's runs on the sweep's engine;
* :mod:`.report`: the fit's outputs (params directory, JSON, plot).

Numerics that need no bag (sensor models, the driven twin, noise estimates) are in
:mod:`fishtail_twin.core`.
"""
