"""backward_rate: the BDF used for dmu/dt and for the added-mass acceleration of the loads."""

import numpy as np

from fishtail_twin.core.hydro.solver import backward_rate


def test_no_history_gives_zero_and_bdf1_is_exact_for_lines():
    x = np.array([1.0, -2.0])
    np.testing.assert_array_equal(backward_rate(x, 0.1, []), 0.0)
    # x(t) = 3 t + 1 -> dx/dt = 3 exactly with one past value
    np.testing.assert_allclose(backward_rate(np.array([1.3]), 0.1, [(0.0, np.array([1.0]))]), 3.0)


def test_bdf2_is_exact_for_quadratics_on_a_non_uniform_grid():
    def f(t):
        return np.array([2.0 * t**2 - t + 0.5])

    t2, t1, t = 0.0, 0.03, 0.05  # steps of 0.03 then 0.02 s
    rate = backward_rate(f(t), t, [(t1, f(t1)), (t2, f(t2))])
    np.testing.assert_allclose(rate, 4.0 * t - 1.0, rtol=1e-12)  # d/dt (2t^2 - t) at t
