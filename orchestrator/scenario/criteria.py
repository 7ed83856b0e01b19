"""Pass criteria of a scenario (SCENARIOS.md `criteria`) evaluated on a recorded run.

A RunRecord holds one sample per control tick. When the robot fell, only the
samples up to the fall (t_s <= fell_at_s) count for the other criteria: the
fall itself is what `no_fall` reports.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ismpc.fmus.common.errors import IsmpcError

from ismpc.orchestrator.scenario.types import Criteria

SPEED_WINDOW_S = 1.0   # averaging window of the max_speed_mps metric


@dataclass(frozen=True)
class RunRecord:
    """Signals of one run, sampled at each control tick (N samples, t_s increasing)."""

    t_s: np.ndarray                # (N,) simulated time, s
    com_position_m: np.ndarray     # (N, 3) plant CoM, world frame, m
    com_height_ref_m: np.ndarray   # (N,) MPC reference CoM z (absolute), m; NaN where none
    commanded_vx_mps: np.ndarray   # (N,) commanded sagittal velocity, m/s; NaN for footstep plans
    fell_at_s: float | None = None
    fall_reason: str | None = None
    overhang_contact: np.ndarray | bool = False   # (N,) per tick, or one flag for the run
    phase: np.ndarray | None = None           # (N,) MPC phase of each tick ("single", "double", "flight")
    sole_contact: np.ndarray | None = None    # (N,) a sole touched the ground during the tick; None: unmeasured

    def __post_init__(self) -> None:
        n = np.shape(self.t_s)[0] if np.ndim(self.t_s) == 1 else -1
        expected = {"t_s": (n,), "com_position_m": (n, 3), "com_height_ref_m": (n,),
                    "commanded_vx_mps": (n,)}
        for name, shape in expected.items():
            if np.shape(getattr(self, name)) != shape:
                raise IsmpcError(f"RunRecord.{name} has shape {np.shape(getattr(self, name))}, "
                                 f"expected {shape} (N = len(t_s) samples)")
        for name in ("phase", "sole_contact"):
            if getattr(self, name) is not None and np.shape(getattr(self, name)) != (n,):
                raise IsmpcError(f"RunRecord.{name} has shape {np.shape(getattr(self, name))}, expected ({n},)")
        if np.ndim(self.overhang_contact) not in (0, 1) or (
                np.ndim(self.overhang_contact) == 1 and len(self.overhang_contact) != n):
            raise IsmpcError("RunRecord.overhang_contact must be one bool or one per sample")

    def upto_fall(self) -> "RunRecord":
        """The samples at or before the fall (all of them when the robot did not fall)."""
        if self.fell_at_s is None:
            return self
        keep = np.asarray(self.t_s) <= self.fell_at_s + 1e-12
        contact = self.overhang_contact
        if np.ndim(contact) == 1:
            contact = np.asarray(contact)[keep]
        phase, sole = (None if v is None else np.asarray(v)[keep] for v in (self.phase, self.sole_contact))
        return RunRecord(np.asarray(self.t_s)[keep], np.asarray(self.com_position_m)[keep],
                         np.asarray(self.com_height_ref_m)[keep],
                         np.asarray(self.commanded_vx_mps)[keep], self.fell_at_s,
                         self.fall_reason, contact, phase, sole)


@dataclass(frozen=True)
class CriterionResult:
    """Outcome of one criterion: the measured value (unit of the criterion) against its limit."""

    passed: bool
    value: float | None
    limit: float | None
    note: str = ""   # why it failed or could not be evaluated; not part of summary.json


def com_x_speed_mps(record: RunRecord) -> np.ndarray:
    """CoM x speed at each sample by finite differences (central inside, one-sided at the ends)."""
    t = np.asarray(record.t_s, dtype=float)
    if len(t) < 2:
        return np.full(len(t), np.nan)
    return np.gradient(np.asarray(record.com_position_m, dtype=float)[:, 0], t)


def progress_m(record: RunRecord) -> float | None:
    """CoM x at the last sample minus at the first, m."""
    x = np.asarray(record.com_position_m, dtype=float)[:, 0]
    return float(x[-1] - x[0]) if len(x) else None


def max_speed_mps(record: RunRecord, window_s: float = SPEED_WINDOW_S) -> float | None:
    """Highest CoM x speed averaged over any window of window_s (the whole run if shorter), m/s."""
    t = np.asarray(record.t_s, dtype=float)
    x = np.asarray(record.com_position_m, dtype=float)[:, 0]
    if len(t) < 2 or t[-1] <= t[0]:
        return None
    if t[-1] - t[0] < window_s:
        return float((x[-1] - x[0]) / (t[-1] - t[0]))
    end = np.searchsorted(t, t + window_s - 1e-9)
    ok = end < len(t)
    start, end = np.nonzero(ok)[0], end[ok]
    return float(np.max((x[end] - x[start]) / (t[end] - t[start])))


def _flight_labels(record: RunRecord) -> tuple[np.ndarray, np.ndarray]:
    """(flight, label): per tick, whether its MPC phase is "flight", and the number (from 1) of
    the flight phase it is in; a flight phase is a maximal run of consecutive flight ticks."""
    flight = np.asarray(record.phase) == "flight"
    starts = flight & ~np.concatenate([[False], flight[:-1]])
    return flight, np.cumsum(starts)


def flight_counts(record: RunRecord) -> tuple[int | None, int | None]:
    """(planned flight phases, those during which no sole touched the ground): a flight phase is a
    maximal run of consecutive ticks whose MPC phase is "flight"; one that the record ends inside
    (a fall) counts only up to there. None where the record has no phases or no contact data."""
    if record.phase is None:
        return None, None
    flight, label = _flight_labels(record)
    flights = int(label[-1]) if len(label) else 0
    if record.sole_contact is None:
        return flights, None
    touched = set(label[flight & np.asarray(record.sole_contact, dtype=bool)])
    return flights, flights - len(touched)


def flights_landed_early(record: RunRecord) -> int | None:
    """Flights (as in flight_counts) whose only sole contact came in their last control period:
    the landing foot met the ground less than one period before the planned touchdown. None
    where the record has no phases or no contact data."""
    if record.phase is None or record.sole_contact is None:
        return None
    flight, label = _flight_labels(record)
    contact = flight & np.asarray(record.sole_contact, dtype=bool)
    last = flight & ~np.concatenate([flight[1:], [False]])      # a flight's last tick (or the record's)
    return len(set(label[contact & last]) - set(label[contact & ~last]))


def _no_overhang_contact(record: RunRecord) -> CriterionResult:
    contact = np.asarray(record.overhang_contact, dtype=bool)
    if contact.ndim == 0:
        return CriterionResult(not bool(contact), None, None,
                               "touched an overhang" if contact else "")
    if not contact.any():
        return CriterionResult(True, None, None)
    first_s = float(np.asarray(record.t_s)[np.argmax(contact)])
    return CriterionResult(False, first_s, None, f"touched an overhang at t = {first_s:.3f} s")


def _max_com_height_error(record: RunRecord, limit_m: float) -> CriterionResult:
    error_m = np.abs(np.asarray(record.com_position_m)[:, 2] - np.asarray(record.com_height_ref_m))
    error_m = error_m[np.isfinite(error_m)]
    if not len(error_m):
        return CriterionResult(False, None, limit_m, "no sample has a CoM height reference")
    value = float(error_m.max())
    return CriterionResult(value <= limit_m, value, limit_m)


def _max_speed_error(record: RunRecord, limit_mps: float) -> CriterionResult:
    t = np.asarray(record.t_s, dtype=float)
    if len(t) < 2:
        return CriterionResult(False, None, limit_mps, "fewer than 2 samples")
    error = np.abs(com_x_speed_mps(record) - np.asarray(record.commanded_vx_mps, dtype=float))
    last_half = (t >= t[0] + 0.5 * (t[-1] - t[0])) & np.isfinite(error)
    if not last_half.any():
        return CriterionResult(False, None, limit_mps, "no commanded velocity in the last half")
    value = float(np.mean(error[last_half]))
    return CriterionResult(value <= limit_mps, value, limit_mps)


def evaluate_criteria(criteria: Criteria, record: RunRecord) -> dict[str, CriterionResult]:
    """Result of every enabled criterion, keyed by its scenario key, in SCENARIOS.md order."""
    results: dict[str, CriterionResult] = {}
    if criteria.no_fall:
        fell = record.fell_at_s is not None
        results["no_fall"] = CriterionResult(
            not fell, record.fell_at_s, None,
            f"fell at t = {record.fell_at_s:.3f} s: {record.fall_reason or 'unknown reason'}"
            if fell else "")
    kept = record.upto_fall()
    if criteria.min_progress_m is not None:
        value = progress_m(kept)
        results["min_progress_m"] = CriterionResult(
            value is not None and value >= criteria.min_progress_m, value,
            criteria.min_progress_m, "" if value is not None else "no samples")
    if criteria.no_overhang_contact:
        results["no_overhang_contact"] = _no_overhang_contact(kept)
    if criteria.max_com_height_error_m is not None:
        results["max_com_height_error_m"] = _max_com_height_error(
            kept, criteria.max_com_height_error_m)
    if criteria.max_speed_error_mps is not None:
        results["max_speed_error_mps"] = _max_speed_error(kept, criteria.max_speed_error_mps)
    if criteria.min_airborne_fraction is not None:
        results["min_airborne_fraction"] = _min_airborne_fraction(kept, criteria.min_airborne_fraction)
    return results


def _min_airborne_fraction(record: RunRecord, limit: float) -> CriterionResult:
    flights, airborne = flight_counts(record)
    if airborne is None:
        return CriterionResult(True, None, limit, "not measured: the plant has no contacts (model plant)")
    if not flights:
        return CriterionResult(False, None, limit, "no flight was planned")
    value = airborne / flights
    return CriterionResult(value >= limit, value, limit)


def record_metrics(record: RunRecord) -> dict[str, float | str | None]:
    """The metrics of summary.json that come from the record itself (see summary.METRICS)."""
    t = np.asarray(record.t_s, dtype=float)
    flown = record.upto_fall()
    flights, airborne = flight_counts(flown)
    return {
        "sim_time_s": float(t[-1]) if len(t) else 0.0,
        "flights": flights,
        "flights_airborne": airborne,
        "flights_airborne_fraction": airborne / flights if airborne is not None and flights else None,
        "flights_landed_early": flights_landed_early(flown),
        "progress_m": progress_m(record),
        "max_speed_mps": max_speed_mps(record),
        "fell_at_s": record.fell_at_s,
        "fall_reason": record.fall_reason,
    }
