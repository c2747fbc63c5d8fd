"""Unstable limit cycles by shooting with continuation (:func:`continue_cycle`).

Brute force reaches only stable cycles. Three checks with answers known otherwise:

* the Rayleigh oscillator with ``-mu`` (its time reversal): the cycle of amplitude
  ``2 + O(mu^2)`` is unstable, its nontrivial multiplier ``exp(+2 pi mu)`` to first
  order (Liouville, as in :mod:`guideride.analysis.stability.limit_cycles`);
* a subcritical rate law ``F(v) = mu (-v + v^3 - v^5 / 5)``: averaging (the energy fed
  per cycle ``~ -A^2/2 + 3 A^4/8 - A^6/16`` vanishes at ``A^2 = 2`` and ``4``) gives an
  unstable cycle of amplitude ``sqrt 2`` inside a stable one of 2, and Liouville's
  integral ``int F'(x') dt = mu pi (-2 + 3 A^2 - 3 A^4 / 4)`` gives their multipliers
  ``exp(pi mu)`` and ``exp(-2 pi mu)``;
* the AIRTRANS preset with saturating tyres and 20 in*lbf damper friction at 1.4 m/s,
  where ``docs/nonlinear.md`` found a stable cycle of 23.5 mrad and the equilibrium
  both stable: the unstable cycle between them separates the two (a start at 0.9 of
  it dies out, one at 1.1 reaches the stable cycle).
"""

from __future__ import annotations

import numpy as np
import pytest

from guideride.analysis.stability.limit_cycles import (
    RayleighLaw,
    RhsFlow,
    VehicleFlow,
    continue_cycle,
    find_cycles,
)


def _flow(law, h=0.01):
    return RhsFlow(lambda X: np.stack([X[1], -X[0] + law.force(X[1])]), 1, h)


class _Subcritical:
    def __init__(self, mu):
        self.mu = mu

    def force(self, v):
        return self.mu * (-v + v ** 3 - v ** 5 / 5.0)


def test_the_reversed_rayleigh_cycle_is_followed_unstable_along_mu():
    mus = (0.1, 0.07, 0.04, 0.02)
    cs = continue_cycle([_flow(RayleighLaw(-m)) for m in mus], np.array([2.0, 0.0]),
                        2 * np.pi)
    for m, c in zip(mus, cs, strict=True):
        assert c is not None and not c.stable
        assert c.amplitude[0] == pytest.approx(2.0, rel=0.01)
        assert abs(c.multipliers[0] - 1.0) < 1e-6
        assert abs(c.largest_multiplier) == pytest.approx(np.exp(2 * np.pi * m),
                                                          rel=2 * m * m)


def test_a_subcritical_law_has_an_unstable_cycle_inside_the_stable_one():
    mu = 0.05
    fl = _flow(_Subcritical(mu))
    (inner,) = continue_cycle([fl], np.array([1.5, 0.0]), 2 * np.pi)
    (outer,) = continue_cycle([fl], np.array([2.1, 0.0]), 2 * np.pi)
    assert inner.amplitude[0] == pytest.approx(np.sqrt(2.0), rel=0.01)
    assert outer.amplitude[0] == pytest.approx(2.0, rel=0.01)
    assert not inner.stable and outer.stable
    assert abs(inner.largest_multiplier) == pytest.approx(np.exp(np.pi * mu), rel=2 * mu * mu)
    assert abs(outer.largest_multiplier) == pytest.approx(np.exp(-2 * np.pi * mu),
                                                          rel=2 * mu * mu)


def test_the_continuation_stops_where_the_orbit_is_lost():
    # a damped linear oscillator has no periodic orbit: shooting fails there (or finds
    # only the equilibrium), and the flows after it are not tried from a lost orbit
    damped = RhsFlow(lambda X: np.stack([X[1], -X[0] - 0.5 * X[1]]), 1, 0.01)
    rev = _flow(RayleighLaw(-0.05))
    cs = continue_cycle([rev, damped, rev], np.array([2.0, 0.0]), 2 * np.pi)
    assert cs[0] is not None and cs[1] is None and cs[2] is None


def test_the_airtrans_unstable_cycle_separates_rest_from_the_stable_cycle():
    import guideride as gr
    from guideride.vehicle.law_tables import with_law_parameters

    p = with_law_parameters(gr.airtrans(), tyre={"model": "saturating"},
                            damper={"coulomb_torque": "20 in*lbf"}).replace(V=1.4)
    fl = VehicleFlow(p)
    shape, c = VehicleFlow(p, "linear").mode_shape()
    (cy,) = continue_cycle([fl], 4e-3 * shape, 1 / 18.0, section=c)
    assert cy is not None and not cy.stable
    assert 1e-3 < cy.amplitude[c] < 1e-2  # between the 1 and 10 mrad starts
    assert 1.0 < abs(cy.largest_multiplier) < 1.05
    out = find_cycles(fl, np.stack([0.9 * cy.state, 1.1 * cy.state], axis=1), section=c,
                      block=5.0, max_time=120.0, rtol=1e-4, ceiling=1.0)
    assert [o.kind for o in out] == ["equilibrium", "cycle"]
    assert out[1].cycle.stable and out[1].amplitude[c] > 10 * cy.amplitude[c]
