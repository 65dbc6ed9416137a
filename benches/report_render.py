"""The benchmark report's items, targets and Markdown (``report.py`` measures,
this module arranges): ``build`` turns the raw seconds into items and a
summary, ``markdown`` renders them."""

from __future__ import annotations

import math

HINT = 'not installed (`pip install ".[bench]"`)'


def _row(impl: str, computes: str, seconds: float | None, threads: str = "1") -> dict:
    return dict(impl=impl, computes=computes, threads=threads, seconds=seconds)


def _ph(ph: dict, key: str, impl: str, computes: str) -> list[dict]:
    return [_row(f"{impl}, RAYON_NUM_THREADS={n}", computes, ph[n][key], str(n)) for n in sorted(ph)]


def _scaling(ph: dict, key: str) -> dict:
    t1, t2 = ph[1][key], ph[2][key]
    return dict(key=key, t1=t1, t2=t2, speedup=t1 / t2)


def build(meta: dict, sz: dict, ph: dict, pt: dict, notes: dict, sw: dict) -> dict:
    """The report: ``ph`` {threads: {key: s/unit}}, ``pt`` peers' s/unit
    (None: not installed), ``notes`` agreement strings, ``sw`` the sweep."""
    items = {}
    n_b = sz["batch"]
    items["batch"] = dict(
        title=f"Batch: {n_b:,} random pose pairs -> PH quintics + lengths + exact max curvature",
        unit="curve", rate="M curves/s", scale=1e-6,
        rows=_ph(ph, "batch", "phfast `poses_batch(.., metrics=True)` (fused kernel)", "PH quintic, length, exact max |kappa|")
        + _ph(ph, "batch_lazy", "phfast `poses_batch` + `.length` + `.max_curvature` (lazy getters)", "same")
        + [_row("numpy reference (`benches/numpy_reference.py`, first 20 000 pairs)", "same curves, length, exact max |kappa|",
                pt["numpy_batch"]),
           _row("pyclothoids `ClothoidCurve.build_G1` loop (no batch API; one reused C++ object)",
                "G1 clothoid, length, max |kappa| = max(|k0|, |k1|) (exact: kappa linear in s)", pt["clothoid_batch"])],
        scaling=_scaling(ph, "batch"), notes=[notes.get("batch_numpy", ""), notes.get("batch_clothoid", "")])
    items["single"] = dict(
        title="One call: a single curve between two poses, its length and max curvature",
        unit="call", rate="M calls/s", scale=1e-6,
        rows=_ph(ph, "single_pose", "phfast `PHQuintic.from_poses(Pose, Pose)` + length + max_curvature", "PH quintic, L, max |kappa|")
        + _ph(ph, "single_tuple", "phfast `from_poses(tuple, tuple)` + length + max_curvature", "same")
        + _ph(ph, "build_pose", "phfast `from_poses(Pose, Pose)` only", "the curve (metrics not read)")
        + _ph(ph, "build_tuple", "phfast `from_poses(tuple, tuple)` only", "the curve (metrics not read)")
        + [_row("numpy reference, batch of one", "same curve, L, max |kappa|", pt["numpy_single"]),
           _row("pyclothoids `Clothoid.G1Hermite` (public API)", "G1 clothoid, L, max |kappa|", pt["clothoid_single"]),
           _row("pyclothoids `ClothoidCurve().build_G1` (C++ object, no wrapper)", "G1 clothoid, L, max |kappa|",
                pt["clothoid_single_raw"])],
        scaling=_scaling(ph, "single_pose"),
        notes=[f"{sz['single']} distinct pose pairs per sample, one Python call each (one thread whatever "
               "RAYON_NUM_THREADS: the two rows per call show the noise)"])
    n_pts = sz["curves"] * sz["points"]
    items["sampling_batch"] = dict(
        title=f"Sampling, batch: `QuinticBatch.point(ts)`, {sz['points']} parameters x {sz['curves']:,} curves ({n_pts:,} points)",
        unit="point", rate="M points/s", scale=1e-6,
        rows=_ph(ph, "sample_batch", "phfast `QuinticBatch.point(ts)`", "(N, M, 2) points")
        + [_row("numpy: Bernstein basis (M, 6) @ control points (N, 6, 2)", "(N, M, 2) points", pt["numpy_points"])],
        scaling=_scaling(ph, "sample_batch"), notes=[notes.get("sample_numpy", "")])
    items["sampling_single"] = dict(
        title=f"Sampling, one curve: `PHQuintic.point(ts)`, {sz['m_single']} parameters",
        unit="point", rate="M points/s", scale=1e-6,
        rows=_ph(ph, "sample_single", "phfast `PHQuintic.point(ts)`", "(M, 2) points")
        + [_row("bezier `Curve.evaluate_multi(ts)`, degree 5, the same control points", "(2, M) points", pt["bezier_points"])],
        scaling=_scaling(ph, "sample_single"), notes=[notes.get("sample_bezier", "")])
    what = (f"{sz['clear']} local-planner curves (chord 5-30 m) around a {{}} of radius 4 m at (20, 20); "
            f"{notes.get('clear_crossing', '')}. Shapely: the first {sz['clear_shapely']} curves, each sampled "
            "arc-uniformly into a LineString whose chord error kappa_max h^2/8 is within phfast's certified "
            "tolerance (1e-9 x the scene's extent); only `shapely.distance` is timed (sampling and LineString "
            "construction excluded, in shapely's favour).")
    items["clear_circle"] = dict(
        title="Clearance, one curve vs a circle (certified minimum distance)", unit="curve", rate="M curves/s", scale=1e-6,
        rows=_ph(ph, "clear_circle", "phfast `PHQuintic.clearance(Circle)`", "certified distance, 1e-9 relative")
        + [_row("shapely: `distance(LineString, Point) - r` at the certified accuracy", "polyline distance (exact circle)",
                pt.get("shapely_circle")),
           _row("shapely: `distance(LineString, Point.buffer(r))` (64-gon) at the certified accuracy",
                "polyline to a 64-gon (its chord error r(1 - cos(pi/64)) = 4.8 mm)", pt.get("shapely_buffer")),
           _row("shapely: `distance(LineString, Point) - r`, 1 000-point polyline", "polyline distance (~1e-5 m error)",
                pt.get("shapely_circle_1k"))],
        scaling=_scaling(ph, "clear_circle"), notes=[what.format("circle"), notes.get("clear_shapely", "")])
    items["clear_octagon"] = dict(
        title="Clearance, one curve vs a regular octagon", unit="curve", rate="M curves/s", scale=1e-6,
        rows=_ph(ph, "clear_octagon", "phfast `PHQuintic.clearance(Polygon)`", "certified distance, 1e-9 relative")
        + [_row("shapely: `distance(LineString, Polygon)` at the certified accuracy", "polyline distance",
                pt.get("shapely_octagon")),
           _row("shapely: `distance(LineString, Polygon)`, 1 000-point polyline", "polyline distance (~1e-5 m error)",
                pt.get("shapely_octagon_1k"))],
        scaling=_scaling(ph, "clear_octagon"), notes=[what.format("regular octagon (circumradius 4 m)").replace(
            " of radius 4 m", "")])
    sweep_what = (f"the paper's scenario, {sw['n']} x {sw['n']} start x goal headings ({sw['step']:g} degree steps), "
                  "every method of `SWEEP_METHODS` (fair baseline, paper rule, auto rule), 2 spawned worker processes")
    items["sweep"] = dict(
        title="Heading sweep, both methods", unit="sweep", rate="sweeps/s", scale=1.0,
        rows=[_row("phfast `experiments.sweep`" + ("" if sw["full"] else " (coarse; pass --sweep for the 5-degree one)"),
                   sweep_what, sw["seconds"], "2 processes")],
        scaling=None, notes=[] if sw["full"] else [
            f"Not the 5-degree sweep: {sw['estimate']:.0f} s for 72 x 72 by scaling this coarse one per heading pair "
            "(an overestimate: it includes the pool's start-up); the target is judged only with --sweep."])
    items["separation"] = dict(
        title="Swarm separation: 100 UAVs, every pair's certified closest approach at constant speed",
        unit="matrix", rate="matrices/s", scale=1.0,
        rows=_ph(ph, "separation_cutoff", "phfast `separation_matrix(paths, speeds, cutoff=10)`",
                 "certified below 10 m, box bound above")
        + _ph(ph, "separation_all", "phfast `separation_matrix(paths, speeds)`", "all 4 950 pairs certified"),
        scaling=_scaling(ph, "separation_cutoff"),
        notes=["Scene of `benches/bench_planning.py`: line abreast 12 m apart over 500 m. No peer computes a "
               "certified time-synchronised separation.", notes.get("separation", "")])
    return dict(meta=meta, sizes=sz, items=items, summary=summary(ph, pt, sw), notes=notes)


def summary(ph: dict, pt: dict, sw: dict) -> list[dict]:
    p2 = ph[2]

    def ratio(peer: str, key: str) -> float | None:
        return None if pt.get(peer) is None else pt[peer] / p2[key]

    rows = [
        ("batch throughput, 2 threads", ">= 10 M curves/s", 1e-6 / p2["batch"], 10.0, "M curves/s"),
        ("batch vs Clothoids' batch build", ">= 8x", ratio("clothoid_batch", "batch"), 8.0, "x"),
        ("one call, `Pose` inputs (+ length + max kappa)", "<= 0.5 us", 1e6 * p2["single_pose"], -0.5, "us"),
        ("one call, tuple inputs (+ length + max kappa)", "<= 0.5 us", 1e6 * p2["single_tuple"], -0.5, "us"),
        ("batch sampling `QuinticBatch.point`, 2 threads", ">= 1 G points/s", 1e-9 / p2["sample_batch"], 1.0, "G points/s"),
        ("single-curve `PHQuintic.point` vs bezier", "comparison", ratio("bezier_points", "sample_single"), None, "x"),
        ("clearance, one curve vs a circle", "<= 0.3 us", 1e6 * p2["clear_circle"], -0.3, "us"),
        ("clearance vs a circle, vs shapely at certified accuracy", ">= 25x", ratio("shapely_circle", "clear_circle"), 25.0, "x"),
        ("clearance, one curve vs an octagon", "<= 2 us", 1e6 * p2["clear_octagon"], -2.0, "us"),
        ("clearance vs an octagon, vs shapely at certified accuracy", ">= 25x", ratio("shapely_octagon", "clear_octagon"), 25.0, "x"),
        ("5-degree heading sweep, both methods, 2 processes", "<= 30 s", sw["seconds"] if sw["full"] else None, -30.0, "s"),
        ("swarm separation, 100 UAVs, cutoff 10 m", "<= 10 ms", 1e3 * p2["separation_cutoff"], -10.0, "ms"),
    ]
    out = []
    for name, target, value, bound, unit in rows:
        if value is None:
            met = "not measured" if "sweep" in name else "peer not installed"
        elif bound is None:
            met = "n/a (comparison)"
        else:
            met = "met" if (value >= bound if bound > 0 else value <= -bound) else "**not met**"
        out.append(dict(item=name, target=target, measured=value, unit=unit, met=met))
    return out


# ----------------------------------------------------------------------------- Markdown

def _time(s: float | None) -> str:
    if s is None:
        return HINT
    for f, u in ((1.0, "s"), (1e-3, "ms"), (1e-6, "us"), (1e-9, "ns")):
        if s >= f or u == "ns":
            return f"{s / f:.3g} {u}"
    return ""


def _load(v: float | None) -> str:
    return "?" if v is None else f"{v:.2f}"


def _num(v: float | None, unit: str) -> str:
    if v is None:
        return "-"
    return f"{v:.3g} {unit}" if unit != "x" else f"{v:.3g}x"


def markdown(rep: dict) -> str:
    m = rep["meta"]
    peers = ", ".join(f"{k} {v}" if v else f"{k} not installed" for k, v in m["peers"].items())
    out = ["# phfast benchmark report", ""]
    if m["label"]:
        out += [f"**{m['label']}**", ""]
    out += [f"Generated by `python benches/report.py{' --quick' if m['quick'] else ''}` on {m['date']} "
            f"(commit {m['commit']}, {m['elapsed_s']} s).", "",
            f"- machine: {m['cpu_count']} CPUs ({m['cpu_model']}), 1-minute load average {_load(m.get('load_average_start'))} "
            f"at the start, {_load(m['load_average'])} at the end (other processes inflate wall-clock figures)",
            f"- Python {m['python']}, phfast {m['phfast']}; peers: {peers}; OPENBLAS_NUM_THREADS={m['openblas_threads']}",
            "- timing: best of k samples (`time.perf_counter_ns`), each sample repeating the work until it lasts "
            f">= {'0.02' if m['quick'] else '0.2'} s; phfast in subprocesses with RAYON_NUM_THREADS=1 and =2, peers "
            "in the parent (one thread, except numpy's BLAS); same run, same inputs.",
            "- ratio = the row's time / phfast's 2-thread time (> 1: phfast is faster).", "",
            "## Summary", "", "| target | required | measured | met |", "|---|---|---:|---|"]
    for r in rep["summary"]:
        out.append(f"| {r['item']} | {r['target']} | {_num(r['measured'], r['unit'])} | {r['met']} |")
    for key, it in rep["items"].items():
        ref = next((r["seconds"] for r in it["rows"] if r["threads"] == "2"), it["rows"][0]["seconds"])
        out += ["", f"## {it['title']}", "", f"| implementation | computes | time per {it['unit']} | {it['rate']} | ratio |",
                "|---|---|---:|---:|---:|"]
        for r in it["rows"]:
            s = r["seconds"]
            rate = "-" if s is None else f"{it['scale'] / s:.3g}"
            ratio = "-" if s is None or ref is None else f"{s / ref:.3g}"
            cells = (r["impl"], r["computes"], _time(s), rate, ratio)
            out.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
        if it["scaling"]:
            sc = it["scaling"]
            out.append("")
            out.append(f"Thread scaling: {_time(sc['t1'])} on 1 thread, {_time(sc['t2'])} on 2: "
                       f"**{sc['speedup']:.2f}x**.")
        for n in it["notes"]:
            if n:
                out += ["", n if n.endswith(".") else n + "."]
    return "\n".join(out) + "\n"
