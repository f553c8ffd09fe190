"""Free-running at the wall clock's rate (100 Hz, Case 1's step): the plant's report of late
steps and the control loop's latency. Whether a step is late depends on the machine's load, so
this checks that the report is produced and that its counts agree with one another; the 60-s
measurement is in docs/performance.md."""

from __future__ import annotations

import pytest

from ros_helpers import CASE1, controller_process, stop

pytestmark = pytest.mark.ros

STEPS = 301  # 3 s at 100 Hz: the first odometry, then 300 steps


def test_realtime_report_is_consistent() -> None:
    from coxswain.ros import PlantNode

    child = controller_process(str(CASE1))
    try:
        with PlantNode(CASE1) as plant:
            report = plant.run_realtime(STEPS)
            k = plant.sim.k
    finally:
        stop(child)
    n = STEPS - 1
    assert report.steps == n and k == n
    assert report.period_ms == pytest.approx(10.0, rel=1e-12)
    assert 0 <= report.late_steps <= n and report.fresh + report.stale == n
    # One command at most per odometry published (the first and one after each step), and
    # every step that applied a fresh command had received one.
    assert report.fresh <= report.commands <= n + 1
    assert report.commands == len(report.latencies_ms) > 0
    assert 0 < report.latency_median_ms <= report.latency_max_ms == max(report.latencies_ms)
    assert report.max_lateness_ms >= 0 and report.rate_hz > 0
    # A step is due every period: the run takes at least n periods, so its rate is at most
    # 100 Hz (to the clock's resolution).
    assert report.rate_hz <= 100.0 * (1 + 1e-6)
    assert set(report.as_dict()) == set(report.__dict__) - {"latencies_ms"}
