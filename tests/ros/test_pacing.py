"""Real-time lag reports (fishtail_twin.ros.pacing) on an injected clock: no timing."""

from __future__ import annotations

import pytest

from fishtail_twin.ros.pacing import LagMonitor

DT = 0.02


class FakeClock:
    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def run(monitor: LagMonitor, clock: FakeClock, lags: list[float]) -> list[tuple[int, str]]:
    """Step k goes out ``lags[k]`` s after it is due; returns the reports by step."""
    reports = []
    for k, lag in enumerate(lags):
        clock.now = monitor.anchor + k * DT + lag
        text = monitor.observe(k * DT)
        if text:
            reports.append((k, text))
    return reports


@pytest.fixture
def clock():
    return FakeClock()


def test_on_time_steps_wait_and_are_never_reported(clock):
    m = LagMonitor(DT, clock=clock)
    m.start(0.0)
    clock.now += 0.005
    assert m.wait_s(DT) == pytest.approx(DT - 0.005)
    assert run(m, clock, [0.001] * 3000) == []  # 60 s of steps 1 ms late
    assert m.stats.reports == 0 and m.stats.late_steps == 0
    assert m.stats.max_lag_s == pytest.approx(0.001)


def test_a_hiccup_that_catches_up_is_measured_but_not_reported(clock):
    # One 40 ms stall every second (the old spurious report), caught up in a few steps.
    lags = []
    for _ in range(60):
        lags += [0.0] * 45 + [0.04, 0.03, 0.015, 0.01, 0.0]
    m = LagMonitor(DT, clock=clock)
    m.start(0.0)
    assert run(m, clock, lags) == []
    assert m.stats.max_lag_s == pytest.approx(0.04)
    assert m.stats.late_steps == 2 * 60  # the 40 and 30 ms steps
    assert m.finish((len(lags) - 1) * DT) is None


def test_falling_behind_is_reported_with_the_amount_then_caught_up(clock):
    # 1 s on time, then 1 s at half speed (each step 10 ms later), then on time again.
    lags = [0.0] * 50 + [0.01 * (i + 1) for i in range(50)] + [0.0] * 50
    m = LagMonitor(DT, hold_s=0.5, period_s=1.0, clock=clock)
    m.start(0.0)
    reports = run(m, clock, lags)
    # Late by more than dt from k = 52 (30 ms); 17 steps later it has lasted 0.51 s.
    assert [k for k, _ in reports] == [52 + 17, 100]
    first = reports[0][1]
    assert "behind the wall clock by 0.200 s" in first and "largest lag 0.200 s" in first
    assert "real-time factor 0.67" in first  # 17 steps of 0.02 s in 0.51 s
    assert "caught up" in reports[1][1] and "largest lag 0.500 s" in reports[1][1]
    assert m.stats.reports == 1 and m.stats.max_lag_s == pytest.approx(0.5)


def test_reports_at_most_once_a_period_and_still_behind_at_the_end(clock):
    lags = [0.03 + 0.002 * i for i in range(200)]  # 4 s, always behind and growing
    m = LagMonitor(DT, hold_s=0.5, period_s=1.0, clock=clock)
    m.start(0.0)
    reports = run(m, clock, lags)
    times = [m.anchor + k * DT + lags[k] for k, _ in reports]
    assert len(reports) >= 3
    assert all(b - a >= 1.0 for a, b in zip(times, times[1:], strict=False))
    # A run that ends behind, before the hold time was up, is reported at its end.
    m2 = LagMonitor(DT, hold_s=0.5, clock=clock)
    m2.start(0.0)
    assert run(m2, clock, [0.0] * 10 + [0.05] * 5) == []
    text = m2.finish(14 * DT)
    assert text is not None and "behind the wall clock by 0.050 s" in text
    assert m2.stats.reports == 1


def test_start_restarts_real_time_without_a_report(clock):
    m = LagMonitor(DT, hold_s=0.1, clock=clock)
    m.start(0.0)
    assert run(m, clock, [0.05] * 3) == []
    clock.now += 30.0  # a pause between two run_until: not lag
    m.start(2 * DT)
    clock.now = m.anchor + 3 * DT
    assert m.observe(3 * DT) is None and m.finish(3 * DT) is None
