"""The sea of WORLD §7–8: wave spectra.

``spectrum(kind, omega, hs, tp, gamma=None)`` is the library's own JONSWAP or
ITTC-modified Pierson–Moskowitz spectrum S(ω) (m²·s/rad) at the angular frequencies
``omega`` (rad/s), for the significant wave height ``hs`` (m) and peak period ``tp`` (s).
"""

from __future__ import annotations

from typing import Optional

import numpy as np
import numpy.typing as npt

from . import _coxswain

__all__ = ["spectrum"]


def spectrum(
    kind: str,
    omega: npt.ArrayLike,
    hs: float,
    tp: float,
    gamma: Optional[float] = None,
) -> npt.NDArray[np.float64]:
    """S(ω) of ``kind`` ("jonswap" or "pm") as a numpy array shaped like ``omega``.

    JONSWAP's peak enhancement ``gamma`` is 3.3 unless given (it must lie in [1, 7]);
    ``"pm"`` takes none. Bad values raise ``ValueError`` naming the argument: a negative or
    NaN frequency (``omega[i]``), ``hs < 0``, ``tp <= 0``, a ``gamma`` outside [1, 7].
    """
    w = np.asarray(omega, dtype=np.float64)
    flat = np.ascontiguousarray(w.reshape(-1))
    return _coxswain.spectrum(kind, flat, float(hs), float(tp), gamma).reshape(w.shape)
