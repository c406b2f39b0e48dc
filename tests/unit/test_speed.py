"""Shaft-speed estimate from the spectrum (harmonic sum), on signals of known speed."""

import numpy as np
import pytest

from bearingsim.analysis import estimate_shaft_speed


def _machine(fr, fs=10_000.0, duration=8.0, line=50.0, seed=0):
    rng = np.random.default_rng(seed)
    t = np.arange(int(duration * fs)) / fs
    x = rng.normal(0.0, 1.0, t.size)
    amps = [0.3, 0.2, 0.08, 0.1, 0.05, 0.06, 0.04, 0.03]  # unbalance, misalignment, ...
    for k, a in enumerate(amps, start=1):
        x += a * np.sin(2 * np.pi * k * fr * t + rng.uniform(0, 6.3))
    x += 0.6 * np.sin(2 * np.pi * line * t) + 0.3 * np.sin(2 * np.pi * 2 * line * t)  # mains, stronger
    return x, fs


@pytest.mark.parametrize("true_rpm, nominal_rpm", [(1776.0, 1800.0), (1512.0, 1500.0), (2079.0, 2100.0)])
def test_estimate_within_0p2_percent(true_rpm, nominal_rpm):
    x, fs = _machine(true_rpm / 60.0)
    est = estimate_shaft_speed(x, fs, nominal_hz=nominal_rpm / 60.0, line_hz=50.0)
    assert est.rpm == pytest.approx(true_rpm, rel=0.002)
    assert len(est.harmonics) >= 4


def test_estimate_without_nominal_over_a_wide_range():
    x, fs = _machine(1776.0 / 60.0, seed=3)
    est = estimate_shaft_speed(x, fs, search_hz=(5.0, 100.0), line_hz=50.0)
    assert est.rpm == pytest.approx(1776.0, rel=0.002)


def test_the_line_frequency_does_not_capture_the_estimate():
    # shaft at 24.0 Hz; 50 Hz mains much stronger than any shaft harmonic, nominal 25 Hz
    x, fs = _machine(24.0, seed=1)
    est = estimate_shaft_speed(x, fs, nominal_hz=25.0, line_hz=50.0)
    assert est.shaft_hz == pytest.approx(24.0, rel=0.002)


def test_a_maximum_on_the_edge_of_the_search_is_not_taken_when_there_is_an_interior_one():
    from bearingsim.analysis.speed import _interior_argmax

    assert _interior_argmax(np.array([9.0, 5.0, 6.0, 7.0, 3.0])) == 3  # the edge's 9 is not a peak
    assert _interior_argmax(np.array([1.0, 2.0, 3.0])) == 2  # no interior maximum: the edge after all
