"""The MCB model (rigs/SPEC.md 7.1) against IEC 60898-1's C-curve bands and the spec's own figures."""
import math

import pytest

from labpanel.engines.plants.mcb import MCB, MCBRating, OFF, ON, TRIPPED, trip_time_from_cold

C3 = MCBRating(rating_a=3.0, curve="C")
HOUR = 3600.0


def cold(rating, multiple):
    t = trip_time_from_cold(rating, multiple * rating.rating_a)
    return math.inf if t is None else t


@pytest.mark.parametrize("rating_a", [1.0, 3.0, 10.0, 32.0])
def test_iec_60898_1_c_curve_bands(rating_a):
    r = MCBRating(rating_a=rating_a, curve="C")
    assert cold(r, 1.13) > HOUR  # conventional non-tripping current: no trip within 1 h
    assert cold(r, 1.45) < HOUR  # conventional tripping current: a trip within 1 h
    # ... also straight after the 1.13 In hour, as the standard runs it
    warm = MCB(r)
    warm.switch_on()
    assert warm.advance(1.13 * rating_a, HOUR) is None
    t = warm.advance(1.45 * rating_a, HOUR)
    assert t is not None and t < HOUR
    assert 1.0 < cold(r, 2.55) < 60.0  # In <= 32 A
    assert cold(r, 5.0) >= 0.1  # lower limit of the instantaneous band: no trip below 0.1 s
    assert cold(r, 10.0) < 0.1  # upper limit: a trip below 0.1 s


@pytest.mark.parametrize("curve, low, high", [("B", 3.0, 5.0), ("C", 5.0, 10.0), ("D", 10.0, 20.0)])
def test_instantaneous_bands_of_each_curve(curve, low, high):
    r = MCBRating(rating_a=3.0, curve=curve)
    assert cold(r, low) >= 0.1 and cold(r, high) < 0.1


@pytest.mark.parametrize("curve, low, high", [("B", 4.0, 7.0), ("C", 7.0, 15.0), ("D", 10.0, 50.0)])
def test_dc_release_is_sqrt2_higher_inside_iec_60898_2_bands(curve, low, high):
    ac, dc = MCBRating(3.0, curve), MCBRating(3.0, curve, dc=True)
    assert dc.magnetic_threshold_a == pytest.approx(math.sqrt(2) * ac.magnetic_threshold_a)
    assert cold(dc, low) >= 0.1 and cold(dc, high) < 0.1


def test_the_spec_figures_for_c3():
    assert trip_time_from_cold(C3, 1.13 * 3) is None
    assert cold(C3, 1.45) == pytest.approx(65.0, abs=0.5)
    assert cold(C3, 2.55) == pytest.approx(12.0, abs=0.05)
    assert cold(C3, 5.0) == pytest.approx(2.8, abs=0.05)
    assert cold(C3, 10.0) == pytest.approx(0.010, abs=1e-12)


def test_cooling_and_hot_reclose():
    mcb = MCB(C3)
    mcb.theta = 1.0
    mcb.cool(28.0)
    assert mcb.theta == pytest.approx(0.5, abs=0.01)  # "to 0.5 in 28 s"
    assert C3.trip_time(1.45 * 3, theta=0.9) == pytest.approx(13.7, abs=0.05)
    assert C3.trip_time(1.45 * 3, theta=0.9) < C3.trip_time(1.45 * 3)


def test_stepping_gives_the_closed_form_trip_instant():
    """Quasi-static steps of 0.05 s trip at the same instant as the closed form (no step error)."""
    for current in (4.17, 4.35, 7.65, 15.0, 30.0):
        mcb = MCB(C3)
        mcb.switch_on()
        t = 0.0
        while True:
            hit = mcb.advance(current, 0.05)
            if hit is not None:
                t += hit
                break
            t += 0.05
        assert t == pytest.approx(C3.trip_time(current), abs=1e-9)
        assert mcb.trip_cause == ("magnetic" if current > 22.5 else "thermal")


def test_trip_free_handle():
    mcb = MCB(C3)
    assert mcb.handle == OFF and not mcb.closed
    assert mcb.switch_on() and mcb.handle == ON
    mcb.advance(30.0, 0.05)
    assert mcb.handle == TRIPPED and not mcb.closed
    assert mcb.switch_on() is False and mcb.handle == TRIPPED  # ON from TRIPPED does nothing
    mcb.switch_off()
    assert mcb.handle == OFF and mcb.switch_on() and mcb.closed
    # closing onto the same fault trips it again (magnetic, 10 ms), never anything worse
    assert mcb.advance(30.0, 0.05) == pytest.approx(0.010)
    assert mcb.handle == TRIPPED
    # an open breaker carries no current whatever it is told: it only cools
    theta = mcb.theta
    assert mcb.advance(30.0, 10.0) is None and mcb.theta < theta


def test_bad_ratings_are_refused():
    with pytest.raises(ValueError, match="B, C or D"):
        MCBRating(3.0, "E")
    with pytest.raises(ValueError, match="above 0"):
        MCBRating(0.0)
