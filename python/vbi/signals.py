"""Filters of the output signals, in one place for the printed peaks, the plots and the sweeps.

Contact forces and pier base shears carry the fast wheel modes (about 1 kHz, the wheel masses
on the contact springs): sampled every 1 ms they alias, so they are read through a centred
moving average of FILTER seconds. The average needs several samples per window; coarser
outputs are shown as they are and said to be raw.
"""
from __future__ import annotations

import numpy as np

FILTER = 0.02             # s: window of the centred moving average
SAMPLES_PER_WINDOW = 4    # the fewest samples in a window for the average to mean anything


def centred_average(t, y, window=FILTER):
    """Mean of y over [t - window/2, t + window/2] (trapezoidal, shortened at the ends)."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    c = np.concatenate(([0.0], np.cumsum(0.5 * (y[1:] + y[:-1]) * np.diff(t))))
    lo_t, hi_t = np.maximum(t - window / 2, t[0]), np.minimum(t + window / 2, t[-1])
    span = hi_t - lo_t
    avg = (np.interp(hi_t, t, c) - np.interp(lo_t, t, c)) / np.where(span > 0, span, 1.0)
    return np.where(span > 0, avg, y)


def interval_of(t) -> float:
    """The output interval of a time column (the most common spacing)."""
    d = np.diff(np.asarray(t, float))
    return float(np.median(d)) if d.size else 0.0


def resolves_filter(interval: float) -> bool:
    return interval * SAMPLES_PER_WINDOW <= FILTER * (1 + 1e-9)


def filtered(t, y) -> tuple[np.ndarray, str]:
    """(the FILTER average of y, its label), or (y, 'raw samples ...') when the output interval
    is too coarse for the average."""
    dt = interval_of(t)
    if resolves_filter(dt):
        return centred_average(t, y), f"{FILTER * 1e3:g} ms centred moving average"
    return np.asarray(y, float), f"raw samples every {dt:g} s (too coarse to average)"


def coarse_interval_warning(interval: float) -> str | None:
    if resolves_filter(interval):
        return None
    return (f"output interval {interval:g} s: the contact forces and pier shears carry ~1 kHz "
            f"wheel modes and the {FILTER * 1e3:g} ms average that reads them needs samples "
            f"every <= {FILTER / SAMPLES_PER_WINDOW:g} s; the plots and peaks show raw, aliased "
            "samples")


def en1990_cutoff(f0: float) -> float:
    """Highest frequency (Hz) of a deck acceleration to consider, EN 1990 Annex A2
    (A2.4.4.2.1): the greater of 30 Hz and 1.5 times the first natural frequency f0."""
    return max(30.0, 1.5 * f0)


def low_pass(t, y, f_cut: float) -> np.ndarray:
    """y without its content above f_cut (Hz): zero-phase (FFT) on the uniform grid of the
    output interval, the ends mirrored so that they do not wrap around; back at the times t."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    dt = interval_of(t)
    n = max(int(round((t[-1] - t[0]) / dt)) + 1, 2)
    grid = t[0] + dt * np.arange(n)
    g = np.interp(grid, t, y)
    mirrored = np.concatenate((g[::-1], g, g[::-1]))
    spectrum = np.fft.rfft(mirrored)
    spectrum[np.fft.rfftfreq(mirrored.size, dt) > f_cut] = 0.0
    return np.interp(t, grid, np.fft.irfft(spectrum, mirrored.size)[n:2 * n])


def resolves(interval: float, f_cut: float) -> bool:
    """Whether samples every `interval` carry frequencies up to f_cut (Nyquist)."""
    return interval * 2 * f_cut <= 1.0
