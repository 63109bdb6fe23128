"""Portable random inputs: one PCG64 stream per (campaign seed, flight index, quantity).

The generator is numpy's ``PCG64`` (PCG XSL-RR 128/64) seeded by numpy's ``SeedSequence``;
both are specified algorithms whose raw 64-bit output numpy keeps stable across versions. The
variates are NOT numpy's ``Generator`` methods (whose streams numpy may change between
releases): they are computed here from the raw 64-bit words by the formulas below, so a table
can be reproduced with any numpy, or in another language.

Stream of a quantity ``name`` in flight ``index`` of a campaign with seed ``seed``::

    PCG64(SeedSequence(entropy=[seed, index], spawn_key=(crc32(name),)))

A flight's inputs depend on (seed, index) only: not on the number of flights, the chunking, the
number of workers or the order the flights run in; and each quantity has its own stream, so
adding a distribution to a campaign does not change the values drawn for the others.

Distributions (a JSON value, or an object with ``"dist"``):

| spec | value | from raw words w (64-bit) |
|---|---|---|
| a number, bool or string | that value | none |
| ``{"dist": "uniform", "low": a, "high": b}`` | a + (b - a) u | u = (w >> 11) 2^-53 in [0, 1) |
| ``{"dist": "loguniform", "low": a, "high": b}`` (a, b > 0) | exp(ln a + (ln b - ln a) u) | as uniform |
| ``{"dist": "normal", "mean": m, "std": s, "low": lo, "high": hi}`` | m + s z, redrawn while outside [lo, hi] (both optional) | Box-Muller: z = sqrt(-2 ln u1) cos(2 pi u2), u1 = ((w1 >> 11) + 1) 2^-53, u2 as u |
| ``{"dist": "integers", "low": a, "high": b}`` | integer in [a, b] (both included) | Lemire: (w r) >> 64 with r = b - a + 1, rejecting the low word below (2^64 - r) mod r |
| ``{"dist": "choice", "values": [...], "p": [...]}`` | one of values (p optional, sums to 1) | without p: index by integers; with p: first i with u < p0 + ... + pi |
| ``{"dist": "sequence", "start": a, "step": s}`` | a + s index (no randomness) | none |
"""

from __future__ import annotations

import json
import math
import zlib

import numpy as np

DISTS = {
    "uniform": ({"low", "high"}, set()),
    "loguniform": ({"low", "high"}, set()),
    "normal": ({"mean", "std"}, {"low", "high"}),
    "integers": ({"low", "high"}, set()),
    "choice": ({"values"}, {"p"}),
    "sequence": (set(), {"start", "step"}),
}
_TWO53 = 2.0 ** -53
_MASK64 = (1 << 64) - 1


class DistributionError(ValueError):
    pass


def stream(seed: int, index: int, name: str) -> np.random.PCG64:
    """The bit generator of quantity ``name`` in flight ``index``."""
    ss = np.random.SeedSequence(entropy=[int(seed), int(index)],
                                spawn_key=(zlib.crc32(name.encode("utf-8")),))
    return np.random.PCG64(ss)


class Stream:
    """Raw 64-bit words of one PCG64 stream and the variates made from them."""

    def __init__(self, seed: int, index: int, name: str):
        self.bg = stream(seed, index, name)

    def word(self) -> int:
        return int(self.bg.random_raw())

    def uniform01(self) -> float:
        return (self.word() >> 11) * _TWO53

    def open01(self) -> float:  # (0, 1]
        return ((self.word() >> 11) + 1) * _TWO53

    def integer(self, low: int, high: int) -> int:
        r = high - low + 1
        m = self.word() * r
        lo = m & _MASK64
        if lo < r:
            t = ((1 << 64) - r) % r
            while lo < t:
                m = self.word() * r
                lo = m & _MASK64
        return low + (m >> 64)

    def normal01(self) -> float:
        u1, u2 = self.open01(), self.uniform01()
        return math.sqrt(-2.0 * math.log(u1)) * math.cos(2.0 * math.pi * u2)


def _num(where, x, integer=False):
    if isinstance(x, bool) or not isinstance(x, (int, float)) or (integer and not isinstance(x, int)):
        raise DistributionError(f"{where} must be {'an integer' if integer else 'a number'}, "
                                f"got {json.dumps(x)}")
    if not math.isfinite(x):
        raise DistributionError(f"{where} must be finite")
    return x


def validate(where: str, spec, integer=False):
    """Check a distribution spec (raises DistributionError naming ``where``); return it."""
    if not isinstance(spec, dict):
        if integer:
            _num(where, spec, integer=True)
        elif not isinstance(spec, (int, float, bool, str)) or spec is None:
            raise DistributionError(f"{where}: a constant must be a number, bool or string, "
                                    f"got {json.dumps(spec)}")
        return spec
    kind = spec.get("dist")
    if kind not in DISTS:
        raise DistributionError(f"{where}.dist: {json.dumps(kind)} is not one of "
                                f"{', '.join(DISTS)} (or give a constant)")
    need, opt = DISTS[kind]
    keys = set(spec) - {"dist"}
    if need - keys:
        raise DistributionError(f"{where}: a {kind} distribution needs "
                                f"{', '.join(sorted(need - keys))}")
    if keys - need - opt:
        raise DistributionError(f"{where}: unknown key(s) {', '.join(sorted(keys - need - opt))} "
                                f"for a {kind} distribution (allowed: {', '.join(sorted(need | opt))})")
    if integer and kind in ("uniform", "loguniform", "normal"):
        raise DistributionError(f"{where} is an integer: use integers, choice, sequence or a "
                                f"constant, not {kind}")
    if kind in ("uniform", "loguniform", "integers"):
        lo = _num(f"{where}.low", spec["low"], integer=(kind == "integers"))
        hi = _num(f"{where}.high", spec["high"], integer=(kind == "integers"))
        if hi < lo:
            raise DistributionError(f"{where}: high ({hi}) < low ({lo})")
        if kind == "loguniform" and lo <= 0:
            raise DistributionError(f"{where}: loguniform needs low > 0")
    elif kind == "normal":
        _num(f"{where}.mean", spec["mean"])
        if _num(f"{where}.std", spec["std"]) < 0:
            raise DistributionError(f"{where}.std must be >= 0")
        lo, hi = spec.get("low", -math.inf), spec.get("high", math.inf)
        if "low" in spec:
            _num(f"{where}.low", lo)
        if "high" in spec:
            _num(f"{where}.high", hi)
        if hi < lo:
            raise DistributionError(f"{where}: high < low")
        if not (lo <= spec["mean"] <= hi):
            raise DistributionError(f"{where}: the mean must lie within [low, high]")
    elif kind == "choice":
        vals = spec["values"]
        if not isinstance(vals, list) or not vals:
            raise DistributionError(f"{where}.values must be a non-empty list")
        if integer:
            for i, v in enumerate(vals):
                _num(f"{where}.values[{i}]", v, integer=True)
        if "p" in spec:
            p = spec["p"]
            if not isinstance(p, list) or len(p) != len(vals):
                raise DistributionError(f"{where}.p must be a list as long as values")
            for i, x in enumerate(p):
                if _num(f"{where}.p[{i}]", x) < 0:
                    raise DistributionError(f"{where}.p[{i}] must be >= 0")
            if abs(sum(p) - 1.0) > 1e-9:
                raise DistributionError(f"{where}.p must sum to 1 (sums to {sum(p)})")
    elif kind == "sequence":
        _num(f"{where}.start", spec.get("start", 0), integer=integer)
        _num(f"{where}.step", spec.get("step", 1), integer=integer)
    return spec


def is_random(spec) -> bool:
    return isinstance(spec, dict) and spec.get("dist") not in (None, "sequence")


def draw(spec, seed: int, index: int, name: str):
    """The value of ``spec`` for flight ``index`` (stream ``name``)."""
    if not isinstance(spec, dict):
        return spec
    kind = spec["dist"]
    if kind == "sequence":
        return spec.get("start", 0) + spec.get("step", 1) * index
    s = Stream(seed, index, name)
    if kind == "uniform":
        lo, hi = float(spec["low"]), float(spec["high"])
        return lo + (hi - lo) * s.uniform01()
    if kind == "loguniform":
        a, b = math.log(spec["low"]), math.log(spec["high"])
        return math.exp(a + (b - a) * s.uniform01())
    if kind == "normal":
        lo, hi = spec.get("low", -math.inf), spec.get("high", math.inf)
        for _ in range(10000):
            x = spec["mean"] + spec["std"] * s.normal01()
            if lo <= x <= hi:
                return x
        raise DistributionError(f"{name}: no draw within [low, high] in 10000 tries")
    if kind == "integers":
        return s.integer(int(spec["low"]), int(spec["high"]))
    if kind == "choice":
        vals = spec["values"]
        if "p" not in spec:
            return vals[s.integer(0, len(vals) - 1)]
        u, acc = s.uniform01(), 0.0
        for v, p in zip(vals, spec["p"]):
            acc += p
            if u < acc:
                return v
        return [v for v, p in zip(vals, spec["p"]) if p > 0][-1]  # rounding of the sum
    raise DistributionError(f"{name}: unknown distribution {kind}")
