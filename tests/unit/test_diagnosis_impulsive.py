"""Impacts without a fault comb: `none`, but not a confident one (issue 11: faulty records with no
significant line got confidence 1.0 for `none`)."""

import numpy as np
import pytest

from bearingsim.analysis.diagnose import diagnose
from bearingsim.analysis.kurtogram import IMPULSIVE_KURTOSIS, _kurt_rows, fast_kurtogram
from bearingsim.analysis.synthetic import fault_signal, healthy_signal
from bearingsim.bearing.catalog import get_bearing

B6203 = get_bearing("skf-6203-2rs-jem")
FS = 12_000.0
FR = 29.6


@pytest.mark.parametrize("duty", [0.1, 1 / 3, 0.5, 1.0])
def test_the_impulsive_threshold_is_an_envelope_on_a_third_of_the_time(duty):
    # K = 1/d - 2 for a complex envelope on (random phase, constant power) a fraction d of the time:
    # the analytic relation behind IMPULSIVE_KURTOSIS = 1 (d = 1/3).
    rng = np.random.default_rng(0)
    n = 300_000
    on = rng.random(n) < duty
    c = np.where(on, np.exp(2j * np.pi * rng.random(n)), 0.0)[None, :]
    assert _kurt_rows(c)[0] == pytest.approx(1 / duty - 2, abs=0.05 / duty)
    if duty == pytest.approx(1 / 3):
        assert 1 / duty - 2 == pytest.approx(IMPULSIVE_KURTOSIS)


def _random_impacts(seed=3):
    # impacts ringing a 3 kHz resonance at a mean rate of 37 Hz with a jitter of a whole period:
    # no line at any rate (the periodic part is exp(-(2 pi)^2 / 2) = 3e-9 of an impact train's)
    return fault_signal(fs=FS, duration=10.0, fault_hz=37.0, resonance_hz=3000.0, damping_ratio=0.05,
                        snr_db=0.0, jitter=1.0, seed=seed).samples


def test_random_impacts_are_impulsive_and_make_none_uncertain():
    d = diagnose(_random_impacts(), FS, B6203, shaft_hz=FR, line_hz=60.0)
    assert d.kurtogram_best.kurtosis > 3 * IMPULSIVE_KURTOSIS
    assert d.diagnosis == "none" and d.impulsive
    assert d.confidence <= 0.5
    assert any("impulsive" in r for r in d.reasons)
    assert d.as_dict()["impulsive"] is True


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_a_healthy_machine_is_not_impulsive(seed):
    from bearingsim.analysis.envelope import default_min_bandwidth
    from bearingsim.bearing.kinematics import characteristic_frequencies

    x = healthy_signal(fs=FS, duration=10.0, shaft_hz=FR, seed=seed)
    cf = characteristic_frequencies(B6203, FR)
    # the bands diagnose allows (at least 3 x max(BPFI, 2 x BSF) wide: N >= 4000 samples, so the
    # Gaussian estimate's spread 2/sqrt(N) is under 0.03). The shaft's amplitude modulation raises K
    # above the Gaussian 0: 60 such records (three bearings, 20-30 Hz) gave median 0.15, max 0.46.
    kg = fast_kurtogram(x, FS, min_bandwidth=default_min_bandwidth(max(cf.bpfi_hz, cf.two_bsf_hz), FS))
    assert kg.best.kurtosis < 0.6 < IMPULSIVE_KURTOSIS
    d = diagnose(x, FS, B6203, shaft_hz=FR, line_hz=60.0)
    assert not d.impulsive
    assert not any("impulsive" in r for r in d.reasons)


def test_a_periodic_fault_is_still_called_when_impulsive():
    from bearingsim.bearing.kinematics import characteristic_frequencies

    cf = characteristic_frequencies(B6203, FR)
    x = fault_signal(fs=FS, duration=10.0, fault_hz=cf.bpfo_hz, resonance_hz=3000.0, damping_ratio=0.05,
                     snr_db=-3.0, jitter=0.005, seed=4).samples
    d = diagnose(x, FS, B6203, shaft_hz=FR, line_hz=60.0)
    assert d.impulsive and d.diagnosis == "outer" and d.confidence > 0.5
