"""Small compiled helpers that generated kernels call (Pulse, Quantizer, Lookup Table)."""
import math

from numba import njit


@njit(cache=True)
def pulse_value(t, amplitude, period, duty, delay):
    """Pulse output at t: amplitude in the first `duty` share of each period after `delay`."""
    if t < delay:
        return 0.0
    phase = (t - delay) % period
    # The solver lands exactly on the falling edge; a rounding hair below it is still the edge.
    if phase < duty * period - 1e-12 * period:
        return amplitude
    return 0.0


@njit(cache=True)
def round_half_away(v):
    """Round to the nearest integer, halves away from zero (as MATLAB's round)."""
    return math.copysign(math.floor(abs(v) + 0.5), v)


@njit(cache=True)
def interp1(u, p, offset, n, extrapolate):
    """Linear interpolation in breakpoints p[offset:offset+n] and values p[offset+n:offset+2n]."""
    xs = offset
    ys = offset + n
    if u <= p[xs]:
        if extrapolate > 0.0:
            return p[ys] + (u - p[xs]) * (p[ys + 1] - p[ys]) / (p[xs + 1] - p[xs])
        return p[ys]
    if u >= p[xs + n - 1]:
        if extrapolate > 0.0:
            a, b = xs + n - 2, xs + n - 1
            return p[ys + n - 1] + (u - p[b]) * (p[ys + n - 1] - p[ys + n - 2]) / (p[b] - p[a])
        return p[ys + n - 1]
    lo, hi = 0, n - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if p[xs + mid] <= u:
            lo = mid
        else:
            hi = mid
    x0, x1 = p[xs + lo], p[xs + hi]
    return p[ys + lo] + (u - x0) * (p[ys + hi] - p[ys + lo]) / (x1 - x0)
