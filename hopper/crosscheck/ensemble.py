"""A swept point as a small ensemble: the same scene filled from several seeds, and what the seeds' scatter says.

One fill seed per point understates the scatter: a DEM run's block error measures the noise of its steady window,
not how much another random fill of the same hopper would differ (two seeds of one wedge point gave mass-flow
indices 0.302 and 0.387, block errors 0.01–0.04). Each point is therefore run from n fill seeds s_0 … s_0 + n − 1
(s_0 the scene's [scene] seed), and a quantity x measured in each (x_k with block error e_k) is reported as

    x̄ = Σ x_k / n,   block error  e_b = √(Σ e_k²) / n,   seed scatter  s = √(Σ (x_k − x̄)² / (n − 1)),

with the error of the mean max(s/√n, e_b): the scatter between seeds already holds each run's own noise, but with
n = 3 it is itself uncertain, so the mean is never given a smaller error than its runs' block errors allow. The
transition is interpolated on the mean index (hopper.crosscheck.index.transition) and also on each seed's own
indices; the spread of the seeds' transitions is its interval.

A member (one seed's run) that clogged, stalled or was cut short has no flow pattern and is left out of the mean
index; the point says how many members it rests on.
"""
from __future__ import annotations

import math
from collections.abc import Sequence

from hopper.crosscheck import index


def seeds(first: int, count: int) -> list[int]:
    """The fill seeds of an ensemble of `count` members starting at the scene's seed `first`."""
    return [first + k for k in range(count)]


def mean_with_errors(values: Sequence[float], errors: Sequence[float | None]) -> dict:
    """x̄, its error, the block error and the seed scatter of the members' values (module docstring); every entry
    None without values, the block error None if a member has none, the scatter None for a single member."""
    n = len(values)
    if n == 0:
        return {"mean": None, "error": None, "block_error": None, "seed_scatter": None}
    mean = math.fsum(values) / n
    block = math.sqrt(math.fsum(e * e for e in errors)) / n if all(e is not None for e in errors) else None
    scatter = math.sqrt(math.fsum((x - mean) ** 2 for x in values) / (n - 1)) if n >= 2 else None
    known = [e for e in (block, None if scatter is None else scatter / math.sqrt(n)) if e is not None]
    return {"mean": mean, "error": max(known) if known else None, "block_error": block, "seed_scatter": scatter}


def _mean_profile(profiles: list[dict]) -> dict | None:
    """The members' velocity profiles averaged bin by bin where they share one θ grid (the same scene's cells), with
    the errors of mean_with_errors; the first member's profile if the grids differ, None without any."""
    if not profiles:
        return None
    first = profiles[0]
    if any(p["theta"] != first["theta"] for p in profiles[1:]):
        return first
    value, error = [], []
    for k in range(len(first["theta"])):
        stats = mean_with_errors([p["velocity_ratio"][k] for p in profiles],
                                 [p["velocity_ratio_error"][k] for p in profiles])
        value.append(stats["mean"])
        error.append(stats["error"])
    return {"theta": list(first["theta"]), "velocity_ratio": value, "velocity_ratio_error": error,
            "theta_reference": math.fsum(p["theta_reference"] for p in profiles) / len(profiles)}


def point(members: list[dict], threshold: float) -> dict:
    """One half-angle's record from its members' records (hopper.crosscheck.points.record, each with its `seed`): the
    same keys, the numbers as ensemble means with their errors, and per quantity `*_block_error` and
    `*_seed_scatter`; `members` keeps each seed's record. Without a member in mass or funnel flow the flow pattern is
    None (clogged, stalled, cut short), or "undetermined" if every run failed."""
    patterned = [m for m in members if m["flow_pattern"] in (index.MASS, index.FUNNEL)]
    rated = [m for m in members if m["dimensionless_discharge"] is not None]
    idx = mean_with_errors([m["mass_flow_index"] for m in patterned], [m["index_error"] for m in patterned])
    rate = mean_with_errors([m["dimensionless_discharge"] for m in rated],
                            [m["dimensionless_discharge_error"] for m in rated])
    mass = mean_with_errors([m["mass_flow_rate"] for m in rated], [m["mass_flow_rate_error"] for m in rated])
    nu = [m["bulk_solid_fraction"] for m in rated if m["bulk_solid_fraction"]]
    left_out = [m for m in members if m not in patterned]
    reasons = "; ".join(f"seed {m['seed']}: {m.get('flow_pattern_reason') or m['reason']}" for m in left_out)
    unsettled = [m["seed"] for m in members if m not in left_out and m.get("settled") is False]
    moving = (f"seed{'s' * (len(unsettled) > 1)} {', '.join(map(str, unsettled))} kept, though the fill had not "
              "settled when the outlet opened (the rate of a bed still moving)") if unsettled else ""
    failed = all(m["flow_pattern"] == index.UNDETERMINED for m in members)  # every run failed: undetermined
    pattern = index.flow_pattern(idx["mean"], threshold) if patterned or failed else None
    first = members[0]
    return {"half_angle": first["half_angle"], "particles": first["particles"],
            "seeds": [m["seed"] for m in members], "members_with_flow_pattern": len(patterned),
            "dimensionless_discharge": rate["mean"], "dimensionless_discharge_error": rate["error"],
            "dimensionless_discharge_block_error": rate["block_error"],
            "dimensionless_discharge_seed_scatter": rate["seed_scatter"],
            "mass_flow_index": idx["mean"], "index_error": idx["error"], "index_block_error": idx["block_error"],
            "index_seed_scatter": idx["seed_scatter"], "flow_pattern": pattern,
            "flow_pattern_reason": (None if pattern is not None else f"no seed has a flow pattern ({reasons})"),
            "seed_flow_patterns": [m["flow_pattern"] for m in members],
            "mass_flow_rate": mass["mean"], "mass_flow_rate_error": mass["error"],
            "bulk_solid_fraction": math.fsum(nu) / len(nu) if nu else None,
            "status": "measured" if patterned else first["status"],
            "reason": "; ".join(r for r in (f"{len(left_out)} of {len(members)} seeds left out ({reasons})"
                                            if left_out else "", moving) if r),
            "wall_time": math.fsum(m["wall_time"] for m in members), "steps": sum(m["steps"] for m in members),
            "run_end": first["run_end"], "source": first["source"],
            "velocity_profile": _mean_profile([m["velocity_profile"] for m in patterned
                                               if m.get("velocity_profile") is not None]),
            "members": members}


def transition(points: list[dict], threshold: float) -> dict:
    """The DEM transition (index.transition) on the points' mean indices, with each seed's own transition and the
    seeds' interval [lowest, highest]: None, with the reason, unless every seed (two at least) crosses within the
    swept range, since a seed that stays on one side puts the interval's end outside it."""
    out = index.transition([p["half_angle"] for p in points], [p["mass_flow_index"] for p in points], threshold)
    by_seed: dict[int, list[tuple[float, float | None]]] = {}
    for p in points:
        for m in p["members"]:
            by_seed.setdefault(m["seed"], []).append(
                (p["half_angle"], m["mass_flow_index"] if m["flow_pattern"] in (index.MASS, index.FUNNEL) else None))
    per_seed = []
    for seed, rows in sorted(by_seed.items()):
        t = index.transition([a for a, _ in rows], [i for _, i in rows], threshold)
        per_seed.append({"seed": seed, "transition_angle": t["transition_angle"],
                         "transition_reason": t["transition_reason"]})
    crossing = [s["transition_angle"] for s in per_seed if s["transition_angle"] is not None]
    closed = len(crossing) == len(per_seed) and len(crossing) >= 2
    interval = [min(crossing), max(crossing)] if closed else None
    out.update(seed_transitions=per_seed, transition_seed_interval=interval,
               transition_seed_interval_reason=None if closed else (
                   f"{len(crossing)} of {len(per_seed)} seeds cross the threshold within the swept range"
                   + ("" if len(per_seed) < 2 else "; " + "; ".join(
                       f"seed {s['seed']}: {s['transition_reason']}" for s in per_seed
                       if s["transition_angle"] is None))
                   + " (an interval needs every seed to cross, and two seeds)"))
    return out
