"""coxswain.sea.spectrum against WORLD §8's formulas evaluated here, and the sea's columns in
the step API's records."""

import math

import numpy as np
import pytest

import coxswain
import coxswain.sea


def jonswap(w, hs, tp, gamma):
    w0 = 2 * math.pi / tp
    sigma = 0.07 if w < w0 else 0.09
    peak = math.exp(-((w - w0) ** 2) / (2 * sigma**2 * w0**2))
    return (
        (1 - 0.287 * math.log(gamma))
        * 5 / 16 * hs**2 * w0**4 * w**-5
        * math.exp(-1.25 * (w0 / w) ** 4)
        * gamma**peak
    )


def pm(w, hs, tp):
    return 487 * hs**2 / tp**4 * w**-5 * math.exp(-1949 / (tp**4 * w**4))


def test_spectra_equal_the_formulas():
    omega = np.linspace(0.05, 4.0, 400)
    got = coxswain.sea.spectrum("jonswap", omega, 2.5, 9.0)
    want = np.array([jonswap(w, 2.5, 9.0, 3.3) for w in omega])
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=0)
    got = coxswain.sea.spectrum("jonswap", omega, 1.0, 6.0, gamma=5.0)
    np.testing.assert_allclose(got, [jonswap(w, 1.0, 6.0, 5.0) for w in omega], rtol=1e-12)
    got = coxswain.sea.spectrum("pm", omega.reshape(20, 20), 3.0, 11.0)
    assert got.shape == (20, 20)
    np.testing.assert_allclose(got.reshape(-1), [pm(w, 3.0, 11.0) for w in omega], rtol=1e-12)


@pytest.mark.parametrize(
    "args, name",
    [
        (("jonswap", [1.0], -1.0, 8.0), "hs"),
        (("jonswap", [1.0], 1.0, 0.0), "tp"),
        (("jonswap", [1.0], 1.0, 8.0, 0.5), "gamma"),
        (("swell", [1.0], 1.0, 8.0), "kind"),
    ],
)
def test_bad_arguments_name_themselves(args, name):
    with pytest.raises(ValueError, match=name):
        coxswain.sea.spectrum(*args)


def test_step_records_carry_the_sea_columns():
    import pathlib

    root = pathlib.Path(__file__).resolve().parents[3]
    sim = coxswain.Simulation(str(root / "scenarios" / "case1-sea4.toml"))
    sim.step()
    row = sim.record
    for column in ["V_rw", "gamma_rw", "wind_X", "wind_Y", "wind_N", "wave_zeta", "wave_X", "wave_Y", "wave_N"]:
        assert column in row and math.isfinite(row[column])
