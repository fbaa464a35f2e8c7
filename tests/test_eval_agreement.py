"""Inter-rater agreement against published worked examples."""

from __future__ import annotations

import math

import numpy as np
import pytest

from anyskill_cli.eval import agreement

n = np.nan
# Krippendorff (2011), "Computing Krippendorff's alpha-reliability": 12 units x 4 observers, with
# missing values; interval alpha = 0.849.
KRIPPENDORFF = np.array([
    [1, 1, n, 1], [2, 2, 3, 2], [3, 3, 3, 3], [3, 3, 3, 3], [2, 2, 2, 2], [1, 2, 3, 4],
    [4, 4, 4, 4], [1, 1, 2, 1], [2, 2, 2, 2], [n, 5, 5, 5], [n, n, 1, 1], [n, 3, n, n],
])
# Shrout & Fleiss (1979), Table 2: 6 targets x 4 judges; ICC(2,1) = 0.29, ICC(2,4) = 0.62.
SHROUT_FLEISS = np.array([[9, 2, 5, 8], [6, 1, 3, 2], [8, 4, 6, 8], [7, 1, 2, 6], [10, 5, 6, 9], [6, 2, 4, 7]], float)


def test_krippendorff_worked_example():
    assert agreement.krippendorff_alpha(KRIPPENDORFF) == pytest.approx(0.849, abs=5e-4)


def test_shrout_fleiss_worked_example():
    assert agreement.icc21(SHROUT_FLEISS) == pytest.approx(0.29, abs=5e-3)
    assert agreement.icc2k(SHROUT_FLEISS) == pytest.approx(0.62, abs=5e-3)


def test_perfect_and_chance_agreement():
    perfect = np.repeat(np.arange(6.0)[:, None], 3, axis=1)
    assert agreement.krippendorff_alpha(perfect) == pytest.approx(1.0)
    assert agreement.icc2k(perfect) == pytest.approx(1.0)
    noise = np.random.default_rng(0).integers(0, 11, size=(400, 3)).astype(float)
    assert abs(agreement.krippendorff_alpha(noise)) < 0.1
    assert math.isnan(agreement.krippendorff_alpha(np.full((4, 3), 5.0)))  # no variation
    assert math.isnan(agreement.icc2k(KRIPPENDORFF))  # incomplete matrix


def test_alpha_interval_contains_alpha():
    lo, hi = agreement.alpha_interval(KRIPPENDORFF, n_resamples=300, seed=1)
    assert lo < agreement.krippendorff_alpha(KRIPPENDORFF) < hi
    assert agreement.alpha_interval(KRIPPENDORFF, n_resamples=50, seed=2) == agreement.alpha_interval(KRIPPENDORFF, n_resamples=50, seed=2)
