"""Statistics across runs for design.

``mpm(maxima)``: the most probable maximum of a response from the maxima of several
realisations (sea-state seeds) of the same conditions, by a Gumbel (extreme value type
I) fit by the method of moments: ``beta = s sqrt(6) / pi``, ``mu = m - gamma beta``
with the sample mean ``m`` and standard deviation ``s`` (``n - 1``) of the maxima; the
MPM is the mode ``mu`` of the fitted law (E. J. Gumbel, *Statistics of Extremes*, 1958).
It refers to the duration over which each maximum was taken: state it beside the value.
The fit is the library's (``drumline::stats``), the same as ``drumline sweep --seeds``.
"""

from __future__ import annotations

from . import _native


def mpm(maxima):
    """The most probable maximum (Gumbel mode) of ``maxima`` (at least two finite
    numbers: a list, array or Series). Raises ``ValueError`` otherwise."""
    return _native.mpm([float(x) for x in maxima])


def gumbel(maxima):
    """The fitted Gumbel law of ``maxima`` as ``(location, scale)``: the location is the
    MPM, the scale ``beta`` its spread."""
    return _native.gumbel_fit([float(x) for x in maxima])
