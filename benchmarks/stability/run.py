#!/usr/bin/python3
"""Stability map (issue 7): where the time-step guard refuses a run, against where a run blows up.

  . tools/mpi_env.sh; /usr/bin/python3 benchmarks/stability/run.py --tsunagi build/app/tsunagi \\
      --work /tmp/stability [--out DIR] [--sweeps dem,interval,size]

Every point of a sweep is run twice with a fixed -dt: with the guard (the default), which
either refuses it (exit status 1 with the message "-dt ... is above the <limit> of <value> s",
before the first step or at the step where the limit falls below -dt) or runs it; and with
-dt_guard false, which runs it whatever the limits say. When the guarded run is accepted it
is the same run as the unguarded one (the guard only reads the limits), and the script checks
that their monitor.csv are identical. Sweeps:

1. dem: a DEM-only bed: 550 glass-like spheres of 2 mm (rho 2500 kg/m3, E 5 MPa, nu 0.45,
   e 0.9, mu 0.3, Hertz-Mindlin), poured at random (solid fraction 0.3) into a closed box of
   16 x 30 x 16 mm and settling under gravity for 0.12 s (they hit the floor and pile up at
   0.5-0.8 m/s). Knob: f = -dt / t_c, t_c the shortest contact time the code states for the
   initial state (its refusal message: a rigid-wall contact at the impact speed of 1 m/s),
   f from 0.01 to 1.5. The guard is tried at the default -dem_dt_fraction 0.05 and at the
   largest it allows, 0.2 (the refusal line the user can move the furthest).
2. interval: a coupled scene, a settling suspension: 859 spheres (rho 2500, E 0.1 MPa) at
   solid fraction 0.3 in air (rho 1.2 kg/m3, mu 1.8e-5 Pa s) in a box of 4 x 6 x 4 gas
   cells of 2.5 d, walls at the bottom and top, periodic across, implicit viscous term (so
   that the gas's own viscous limit does not hide the coupling's). Knob: -coupling_interval
   N at a fixed DEM step h = 2e-5 s (0.038 t_c; d = 1 mm), gas step -dt = N h, run for
   max(50 gas steps, 0.02 s); explicit and semi-implicit schemes.
3. size: the same coupled scene at a fixed gas step -dt = 2 ms, and again at 0.2 ms, for 50 gas steps, the DEM
   steps per gas step chosen by the code (-coupling_interval 0, -dem_dt_fraction 0.2, so that
   the DEM is never the limit), d from 10 um to 2 mm; explicit and semi-implicit. The Stokes
   number is the particle relaxation time against the gas step, St = tau_p / dt, with
   tau_p = m_p / beta_p = rho_p eps d^2 / (150 (1 - eps) mu) the Ergun drag's (the code's
   default law at eps < 0.8) at the nominal eps = 0.7 and zero slip (the code's own limit
   is the smallest m_p/beta_p over the particles, at their slip: about 0.75 of it). The
   gas's relaxation time eps rho_g / beta, the explicit scheme's limit, is a fixed 1.1e-3
   tau_p in this suspension; both are in the CSV.

Each run without the guard (and each accepted one) is judged bounded, blown up or failed.
Blown up means any of:
- it stopped with the loop's "diverged" (no finite stable step: a NaN or infinite velocity),
  its "... became NaN" (or +inf, -inf: a value of the state that is not finite), a solver's
  DIVERGED_NANORINF (non-finite values), or more contacts at one sphere than the
  12 that equal spheres can touch (particles driven into each other);
- the energy in the particles (kinetic + elastic for the DEM scene; particle + gas kinetic
  for the coupled one) at any monitor row exceeds 2 x the energy available: the initial
  kinetic energy plus the potential energy the particles would release if all reached the
  floor, sum (m - rho_g V) g (y - r);
- the largest overlap exceeds 0.5 of the radius (DEM: monitor.csv's max_overlap, of the
  smaller radius, at every monitor row; coupled: from the particle outputs, every 10 gas
  steps, pairs and walls);
- a particle left the box through a wall, or a position is not finite (particle outputs).
Failed: not blown up by these measures, but stopped with another error (a pressure or
implicit viscous solve giving up: DIVERGED_DTOL, _ITS, _INDEFINITE_PC; a timeout): no usable
run either. Bounded: neither. The blow-up line is drawn at the first run that is not bounded
(blown up or failed). A guarded run refused at a later step is judged the same way up to
where it stopped: refused only after it had blown up or failed counts as accepted.

Writes to --out (default --work): stability.csv (one row per point), stability.md (the
tables) and stability.png (a map per sweep). Prints, per sweep and scheme, the refusal line
(first refused knob value), the blow-up line (first blown-up knob value) and their margin.
Exits 1 if any run the guard accepts blows up or fails (the acceptance of issue 7).
"""
import argparse
import csv
import math
import os
import re
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tests", "regression"))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import common  # noqa: E402
import plotlib  # noqa: E402
from plotlib import plt  # noqa: E402

G = 9.81
RHO_P, RHO_G, MU, EPS0 = 2500.0, 1.2, 1.8e-5, 0.7
ENERGY_FACTOR = 2.0   # blown up: energy above this multiple of the energy available
OVERLAP_LIMIT = 0.5   # blown up: overlap above this fraction of the radius

# The refusal message of the run loop (src/core/run_loop.cpp): the limit's name may itself
# contain " of ", so the greedy group takes everything up to the last " of <value> s".
REFUSAL = re.compile(r"-dt (\S+) s is above the (.*) of (\S+) s (for the initial state|at step (\d+))")

DEM_SCENE = [("-particles", None), ("-dem_source", "random"), ("-dem_solid_fraction", "0.3"),
             ("-dem_domain", "0,0,0,0.016,0.03,0.016"), ("-dem_size_parameters", "0.002"),
             ("-dem_density", "2500"), ("-dem_young", "5e6"), ("-dem_poisson", "0.45"),
             ("-dem_restitution", "0.9"), ("-dem_friction", "0.3"), ("-gravity", "0,-9.81,0")]
DEM_BOX = ((0, 0, 0), (0.016, 0.03, 0.016))
DEM_END = 0.12
DEM_FRACTIONS = [0.01, 0.02, 0.045, 0.055, 0.1, 0.18, 0.22, 0.3, 0.4, 0.45, 0.5, 0.55, 0.6, 0.7, 0.8, 1.0, 1.25, 1.5]

INTERVAL_D, INTERVAL_H = 1e-3, 2e-5
INTERVALS = [1, 2, 5, 10, 20, 30, 40, 50, 60, 80, 100, 150, 200, 400, 800]
SIZE_DTS = (2e-3, 2e-4)
SIZES_UM = [10, 15, 20, 25, 30, 35, 40, 50, 70, 100, 200, 400, 700, 1000, 1400, 2000]
SCHEMES = ("explicit", "semi_implicit")


def coupled_scene(d):
    """The settling suspension of particles of diameter d (box in units of d)."""
    h = 2.5 * d
    options = [("-particles", None), ("-fluid", None), ("-dem_source", "random"), ("-dem_solid_fraction", "0.3"),
               ("-dem_size_parameters", repr(d)), ("-dem_density", repr(RHO_P)), ("-dem_young", "1e5"),
               ("-gravity", "0,-9.81,0"), ("-fluid_grid", "4,6,4"),
               ("-fluid_extent", common.csv_list([4 * h, 6 * h, 4 * h])), ("-fluid_density", repr(RHO_G)),
               ("-fluid_viscosity", repr(MU)), ("-fluid_viscous", "implicit")]
    for side in ("xlo", "xhi", "zlo", "zhi"):
        options.append(("-fluid_bc_" + side, "periodic"))
    return options, ((0, 0, 0), (4 * h, 6 * h, 4 * h))


def relaxation_times(d):
    """tau_p = m_p / beta_p and the gas's eps rho_g / beta of the Ergun drag at EPS0, zero slip."""
    beta = 150.0 * (1 - EPS0) ** 2 * MU / (EPS0 * d * d)  # kg/(m3 s), per volume of suspension
    tau_p = RHO_P * (1 - EPS0) / beta
    tau_g = EPS0 * RHO_G / beta
    return tau_p, tau_g


class Runner:
    def __init__(self, args):
        self.args = args
        self.count = 0
        self.wall = 0.0

    def run(self, name, options, guard):
        """Runs one case; returns its folder, exit status, output text, wall time and, if the
        guard refused it, (limit name, limit value, step or None for the initial state)."""
        options = list(options) + ([] if guard else [("-dt_guard", "false")])
        started = time.monotonic()
        try:
            status, text = common.run_tsunagi_refused(self.args.tsunagi, self.args.work, name, options,
                                                      timeout=self.args.timeout)
        except Exception as e:  # a timeout: reported, never taken for bounded
            status, text = -1, "timeout: %s" % e
        wall = time.monotonic() - started
        self.count += 1
        self.wall += wall
        refusal = None
        match = REFUSAL.search(text) if status != 0 else None
        if match and guard:
            refusal = (match.group(2), float(match.group(3)), int(match.group(5)) if match.group(5) else None)
        error = ""
        if status != 0 and not refusal:
            lines = [line for line in text.splitlines() if "error" in line.lower() or "timeout" in line]
            error = (lines[0] if lines else text.strip().splitlines()[-1] if text.strip() else "exit %d" % status)
            # The first sentence, without the advice that follows it.
            error = re.split(r" \(no finite|\. |; (?:try|raise)", error.replace("tsunagi: error: ", ""))[0]
        return {"dir": os.path.join(self.args.work, name), "status": status, "text": text, "wall": wall,
                "refusal": refusal, "error": error}


def read_monitor(run_dir):
    path = os.path.join(run_dir, "monitor.csv")
    if not os.path.isfile(path):
        return None
    try:
        return common.read_csv(path)
    except (common.TsunagiFailed, ValueError):
        return None


def particle_outputs(run_dir):
    import h5py
    try:
        paths = common.field_files(run_dir, "particles")
    except common.TsunagiFailed:  # a run that stopped before its first output
        paths = []
    out = []
    for path in paths:
        with h5py.File(path, "r") as f:
            out.append({k: np.array(f[k], dtype=float) for k in ("position", "radius", "mass", "velocity")})
    return out


def available_energy(first, rho_gas):
    """Initial kinetic energy plus the potential energy released if every particle reached the floor."""
    m, r, x, v = first["mass"], first["radius"], first["position"], first["velocity"]
    buoyant = m - rho_gas * 4.0 / 3.0 * math.pi * r ** 3
    return float(np.sum(0.5 * m * np.sum(v * v, axis=1)) + np.sum(buoyant * G * (x[:, 1] - r)))


def max_overlap(p, box, periodic):
    """Largest overlap / radius in one particle output: pairs (of the smaller radius, periodic
    images on the periodic axes) and the non-periodic walls."""
    x, r = p["position"], p["radius"]
    lo, hi = np.array(box[0], float), np.array(box[1], float)
    worst = 0.0
    for a in range(3):
        if a in periodic:
            continue
        worst = max(worst, float(np.max((r - (x[:, a] - lo[a])) / r)), float(np.max((r - (hi[a] - x[:, a])) / r)))
    length = hi - lo
    for i in range(len(r) - 1):
        dx = x[i + 1:] - x[i]
        for a in periodic:
            dx[:, a] -= length[a] * np.round(dx[:, a] / length[a])
        gap = r[i] + r[i + 1:] - np.sqrt(np.sum(dx * dx, axis=1))
        if gap.size:
            worst = max(worst, float(np.max(gap / np.minimum(r[i], r[i + 1:]))))
    return worst


def evaluate(run, kind, box, periodic):
    """The docstring's verdict: returns ("bounded" | "blown up" | "failed", reasons, energy
    ratio, largest overlap / r)."""
    reasons = []
    error = run["error"] if run["status"] != 0 and not run["refusal"] else ""
    outputs = particle_outputs(run["dir"])
    monitor = read_monitor(run["dir"])
    energy_ratio, overlap = float("nan"), 0.0
    if outputs:
        available = available_energy(outputs[0], 0.0 if kind == "dem" else RHO_G)
        if monitor is not None:
            if kind == "dem":
                energy = monitor["kinetic_energy"] + monitor["elastic_energy"]
                overlap = float(np.max(monitor["max_overlap"])) if np.all(np.isfinite(monitor["max_overlap"])) \
                    else float("inf")
            else:
                energy = monitor["particle_kinetic_energy"] + monitor["gas_kinetic_energy"]
            energy_ratio = float(np.max(energy)) / available if np.all(np.isfinite(energy)) else float("inf")
        if kind != "dem":
            overlap = max(overlap, max(max_overlap(p, box, periodic) for p in outputs))
        lo, hi = np.array(box[0], float), np.array(box[1], float)
        for p in outputs:
            x = p["position"]
            if not np.all(np.isfinite(x)):
                reasons.append("non-finite position")
                break
            walls = [a for a in range(3) if a not in periodic]
            if np.any(x[:, walls] < lo[walls]) or np.any(x[:, walls] > hi[walls]):
                reasons.append("particle left the box")
                break
        if len(set(len(p["radius"]) for p in outputs)) > 1:
            reasons.append("particle count changed")
    if energy_ratio > ENERGY_FACTOR:
        reasons.append("energy %.3g x available" % energy_ratio)
    if overlap > OVERLAP_LIMIT:
        reasons.append("overlap %.3g r" % overlap)
    blown_error = bool(re.search(r"diverged|became (NaN|[+-]inf)|NANORINF|contacts with history", error))
    verdict = "blown up" if (reasons or blown_error) else ("failed" if error else "bounded")
    if error:
        reasons.insert(0, "stopped: " + error[:90])
    return verdict, reasons, energy_ratio, overlap


def point(runner, sweep, series, knob, value, name, options, kind, box, periodic, guards, extra):
    """One sweep point: the guarded run(s) and the unguarded run; returns the CSV row."""
    row = {"sweep": sweep, "series": series, "knob": knob, "value": value}
    row.update(extra)
    free = runner.run(name + "_noguard", options, guard=False)
    verdict, reasons, energy, overlap = evaluate(free, kind, box, periodic)
    row.update({"no_guard": verdict, "no_guard_reason": "; ".join(reasons),
                "energy_ratio": energy, "max_overlap_r": overlap, "no_guard_wall_s": round(free["wall"], 2)})
    for number, (label, guard_options) in enumerate(guards):
        key = "guard" + label
        if number > 0 and row["guard" + guards[0][0]] == "accepted, bounded":
            # The guards are in order of strictness: a run within the stricter limit at every
            # step is within the looser one (the same trajectory): not run again.
            row[key], row[key + "_limit"] = "accepted, bounded", "implied by " + "guard" + guards[0][0]
            row[key + "_accepted_blown"] = False
            continue
        guarded = runner.run(name + "_guard" + label, options + guard_options, guard=True)
        if guarded["refusal"]:
            limit, limit_value, step = guarded["refusal"]
            # Refused at a later step: was it bounded up to there?
            late_blown, late_reasons = (False, [])
            if step is not None:
                late_verdict, late_reasons, _, _ = evaluate(guarded, kind, box, periodic)
                late_blown = late_verdict != "bounded"
            row[key] = ("refused at start" if step is None else "refused at step %d" % step) + \
                       (" (after it had %s: %s)" % (late_verdict, "; ".join(late_reasons)) if late_blown else "")
            row[key + "_limit"] = "%s of %.4g s" % (limit, limit_value)
            row[key + "_dt_over_limit"] = row["dt_s"] / limit_value
            row[key + "_accepted_blown"] = late_blown
        else:
            g_verdict, g_reasons, _, _ = evaluate(guarded, kind, box, periodic)
            g_blown = g_verdict != "bounded"
            same = identical_monitors(guarded["dir"], free["dir"])
            row[key] = ("accepted, %s (%s)" % (g_verdict, "; ".join(g_reasons))) if g_blown else "accepted, bounded"
            row[key + "_limit"] = "" if same else "monitor.csv differs from the unguarded run's"
            row[key + "_accepted_blown"] = g_blown
            row[key + "_same_as_unguarded"] = same
    status = " ".join("%s: %s" % (label.strip("_") or "guard", row["guard" + label][:24]) for label, _ in guards)
    print("  %-14s %-13s %-8s %-10.4g no guard: %-9s %-34s %s" % (sweep, series, knob, value, row["no_guard"],
                                                               row["no_guard_reason"][:34], status))
    sys.stdout.flush()
    return row


def identical_monitors(a, b):
    fa, fb = os.path.join(a, "monitor.csv"), os.path.join(b, "monitor.csv")
    if not (os.path.isfile(fa) and os.path.isfile(fb)):
        return False
    with open(fa) as x, open(fb) as y:
        return x.read() == y.read()


def dem_contact_time(runner):
    """t_c the code states for the initial state of the DEM bed (from its refusal of -dt 1)."""
    run = runner.run("dem_probe", DEM_SCENE + [("-dt", "1"), ("-end_time", repr(DEM_END))], guard=True)
    match = re.search(r"shortest contact time (\S+) s", run["text"])
    if not match:
        sys.exit("the probe run did not state the contact time:\n" + run["text"])
    return float(match.group(1))


def sweep_dem(runner):
    t_c = dem_contact_time(runner)
    print("DEM bed: shortest contact time t_c = %.4g s (the code's, initial state)" % t_c)
    rows = []
    for f in DEM_FRACTIONS:
        dt = f * t_c
        options = DEM_SCENE + [("-dt", repr(dt)), ("-end_time", repr(DEM_END)), ("-output_every", repr(DEM_END / 4)),
                               ("-monitor_every", "5e-4")]
        rows.append(point(runner, "dem", "hertz_bed", "dt/t_c", f, "dem_f%g" % f, options, "dem", DEM_BOX,
                          (), [("_0.05", []), ("_0.2", [("-dem_dt_fraction", "0.2")])],
                          {"dt_s": dt, "t_c_s": t_c, "d_m": 0.002}))
    return rows


def sweep_interval(runner):
    scene, box = coupled_scene(INTERVAL_D)
    tau_p, tau_g = relaxation_times(INTERVAL_D)
    rows = []
    for scheme in SCHEMES:
        for n in INTERVALS:
            dt = n * INTERVAL_H
            steps = max(50, int(math.ceil(0.02 / dt - 1e-9)))
            options = scene + [("-coupling_scheme", scheme), ("-coupling_interval", str(n)), ("-dt", repr(dt)),
                               ("-end_time", repr(steps * dt)), ("-output_every", repr(steps * dt / 5)),
                               ("-monitor_every", repr(dt))]
            rows.append(point(runner, "interval", scheme, "N", n, "interval_%s_%d" % (scheme, n), options,
                              "coupled", box, (0, 2), [("", [])],
                              {"dt_s": dt, "dem_dt_s": INTERVAL_H, "d_m": INTERVAL_D, "St": tau_p / dt,
                               "tau_g_over_dt": tau_g / dt}))
    return rows


def sweep_size(runner):
    rows = []
    for dt in SIZE_DTS:
        for scheme in SCHEMES:
            series = "%s, dt %g ms" % (scheme, dt * 1e3)
            for um in SIZES_UM:
                d = um * 1e-6
                scene, box = coupled_scene(d)
                tau_p, tau_g = relaxation_times(d)
                steps = 50
                options = scene + [("-coupling_scheme", scheme), ("-coupling_interval", "0"),
                                   ("-dem_dt_fraction", "0.2"), ("-dt", repr(dt)),
                                   ("-end_time", repr(steps * dt)), ("-output_every", repr(steps * dt / 5)),
                                   ("-monitor_every", repr(dt))]
                rows.append(point(runner, "size", series, "St", tau_p / dt,
                                  "size_%s_%gms_%dum" % (scheme, dt * 1e3, um), options, "coupled", box, (0, 2),
                                  [("", [])], {"dt_s": dt, "d_m": d, "St": tau_p / dt, "tau_g_over_dt": tau_g / dt}))
    return rows


def lines(rows, guard_key, danger):
    """Where the guard and the blow-ups sit along a series, in the direction of danger: the most
    dangerous accepted point and the first refused point beyond it (the refusal line lies
    between), the first point that is not bounded without the guard (blown up or failed) and the
    last bounded one before it
    (the blow-up line lies between), the margin danger(first blown up) / danger(most dangerous
    accepted) (> 1: every accepted point is safer than every blown-up one), and the accepted
    points that blew up."""
    ordered = sorted(rows, key=lambda r: danger(r["value"]))
    accepted = [r["value"] for r in ordered if not r[guard_key].startswith("refused")]
    last_accepted = accepted[-1] if accepted else None
    beyond = [r["value"] for r in ordered if r[guard_key].startswith("refused")
              and (last_accepted is None or danger(r["value"]) > danger(last_accepted))]
    first_refused = beyond[0] if beyond else None
    blown = [r["value"] for r in ordered if r["no_guard"] != "bounded"]
    first_blown = blown[0] if blown else None
    last_bounded = None
    for r in ordered:
        if r["no_guard"] != "bounded":
            break
        last_bounded = r["value"]
    margin = None
    if last_accepted is not None and first_blown is not None:
        margin = danger(first_blown) / danger(last_accepted)
    bad = [r for r in rows if r[guard_key + "_accepted_blown"]]
    # Against the limit the guard states (at the step it refuses): how far above it a run
    # stayed bounded, and how far above it one blew up.
    over = [(r[guard_key + "_dt_over_limit"], r["no_guard"]) for r in rows if guard_key + "_dt_over_limit" in r]
    bounded_over = [x for x, verdict in over if verdict == "bounded"]
    blown_over = [x for x, verdict in over if verdict != "bounded"]
    return {"last_accepted": last_accepted, "first_refused": first_refused, "first_blown": first_blown,
            "last_bounded": last_bounded, "margin": margin, "accepted_blown": bad,
            "bounded_over": max(bounded_over) if bounded_over else None,
            "blown_over": min(blown_over) if blown_over else None}


def between(a, b):
    """A line between two knob values (geometric mean), or at the one given."""
    if a is None:
        return b
    if b is None:
        return a
    return math.sqrt(a * b)


def danger_of(sweep):
    # dt/t_c and N: larger is more dangerous; St: smaller is.
    return (lambda v: 1.0 / v) if sweep == "size" else (lambda v: v)


def guard_keys(sweep):
    return ["guard_0.05", "guard_0.2"] if sweep == "dem" else ["guard"]


def fmt(v):
    return "—" if v is None else ("%.3g" % v)


def write_outputs(rows, out):
    columns = ["sweep", "series", "knob", "value", "d_m", "dt_s", "t_c_s", "dem_dt_s", "St", "tau_g_over_dt",
               "guard_0.05", "guard_0.05_limit", "guard_0.2", "guard_0.2_limit", "guard", "guard_limit",
               "no_guard", "no_guard_reason", "energy_ratio", "max_overlap_r", "no_guard_wall_s"]
    path = os.path.join(out, "stability.csv")
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for r in rows:
            w.writerow([("%.6g" % r[c]) if isinstance(r.get(c), float) else r.get(c, "") for c in columns])
    md = ["# Stability map", "",
          "Blown up: diverged (NaN), a solver's NANORINF, more than 12 contacts at a sphere, energy above %g x "
          "the energy available, overlap above %g r, or a particle out of the box; failed: stopped by another "
          "solver failure with none of these (benchmarks/stability/run.py)."
          % (ENERGY_FACTOR, OVERLAP_LIMIT), ""]
    summary = []
    for sweep in ("dem", "interval", "size"):
        part = [r for r in rows if r["sweep"] == sweep]
        if not part:
            continue
        keys = guard_keys(sweep)
        md += ["## " + sweep, "", "| series | %s | %s | without the guard | energy / available | max overlap / r |"
               % (part[0]["knob"], " | ".join("with the " + k.replace("_", " -dem_dt_fraction ")
                                               .replace("guard -dem_dt_fraction ", "guard at ") for k in keys)),
               "|---|---|%s---|---|---|" % ("---|" * len(keys))]
        for r in part:
            extra = (" (d %.0f µm)" % (r["d_m"] * 1e6)) if sweep == "size" else ""
            cells = []
            for k in keys:
                cell = r[k]
                if r[k].startswith("refused"):
                    cell += ": " + re.sub(r" \(.*\)", "", r[k + "_limit"])
                cells.append(cell)
            md.append("| %s | %s%s | %s | %s%s | %s | %s |" % (
                r["series"], fmt(r["value"]), extra, " | ".join(cells), r["no_guard"],
                (" (" + r["no_guard_reason"] + ")") if r["no_guard_reason"] else "", fmt(r["energy_ratio"]),
                fmt(r["max_overlap_r"])))
        md.append("")
        for series in sorted(set(r["series"] for r in part)):
            for k in keys:
                L = lines([r for r in part if r["series"] == series], k, danger_of(sweep))
                summary.append((sweep, series, k, L))
    md += ["## Refusal line against blow-up line", "",
           "| sweep | series | guard | most dangerous accepted | first refused beyond it | last bounded | "
           "first not bounded | margin | refused, yet bounded up to dt / limit | not bounded from dt / limit | "
           "accepted and not bounded |",
           "|---|---|---|---|---|---|---|---|---|---|---|"]
    for sweep, series, k, L in summary:
        md.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %d |" % (
            sweep, series, k, fmt(L["last_accepted"]), fmt(L["first_refused"]), fmt(L["last_bounded"]),
            fmt(L["first_blown"]), fmt(L["margin"]), fmt(L["bounded_over"]), fmt(L["blown_over"]),
            len(L["accepted_blown"])))
    md += ["", "margin = first not bounded (blown up or failed) / most dangerous accepted (for St: the inverse), in the direction of "
           "danger; > 1: every run the guard accepts is safer than every run seen to blow up or fail. dt / limit: "
           "-dt over the limit the guard states when it refuses (at that step; the stated value is rounded "
           "down to 3 digits), the largest among the refused points that stayed bounded without the guard and "
           "the smallest among those that blew up or failed."]
    with open(os.path.join(out, "stability.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    return summary


def plot(rows, summary, out):
    sweeps = [s for s in ("dem", "interval", "size") if any(r["sweep"] == s for r in rows)]
    fig, axes = plt.subplots(len(sweeps), 2, figsize=(15, 3.6 * len(sweeps)), squeeze=False)
    titles = {"dem": "DEM bed: -dt / t_c", "interval": "coupled, d = 1 mm: -coupling_interval N (DEM step 2e-5 s)",
              "size": "coupled, gas step 2 or 0.2 ms: St = tau_p / dt (d 10 um - 2 mm; danger to the right)"}
    for ax, ax2, sweep in zip(axes[:, 0], axes[:, 1], sweeps):
        part = [r for r in rows if r["sweep"] == sweep]
        keys = guard_keys(sweep)
        labels = []
        labelled = set()  # the verdicts in the legend already
        y = 0
        for series in sorted(set(r["series"] for r in part)):
            mine = sorted([r for r in part if r["series"] == series], key=lambda r: r["value"])
            x = np.array([r["value"] for r in mine])
            verdicts = np.array([r["no_guard"] for r in mine])
            blown = verdicts != "bounded"
            for verdict, style, extra in (("bounded", "o", {"color": "tab:green", "ms": 7}),
                                          ("blown up", "x", {"color": "tab:red", "ms": 9, "mew": 2}),
                                          ("failed", "^", {"color": "tab:orange", "ms": 8})):
                mask = verdicts == verdict
                first = verdict not in labelled and (mask.any() or verdict != "failed")
                labelled.update([verdict] if first else [])
                ax.plot(x[mask], [y] * int(mask.sum()), style, label="no guard: " + verdict if first else None,
                        **extra)
            labels.append("%s, no guard" % series)
            bottom = y
            for k in keys:
                y += 1
                state = [r[k] for r in mine]
                start = np.array([s == "refused at start" for s in state])
                later = np.array([s.startswith("refused at step") for s in state])
                bad = np.array([r[k + "_accepted_blown"] for r in mine])
                ok = ~start & ~later & ~bad
                ax.plot(x[ok], [y] * int(ok.sum()), "o", mfc="none", color="tab:green", ms=7,
                        label="guard: accepted, bounded" if y == 1 else None)
                ax.plot(x[start], [y] * int(start.sum()), "s", color="0.45", ms=7,
                        label="guard: refused at start" if y == 1 else None)
                ax.plot(x[later], [y] * int(later.sum()), "D", mfc="none", color="0.3", ms=7,
                        label="guard: refused at a later step" if y == 1 else None)
                ax.plot(x[bad], [y] * int(bad.sum()), "*", color="magenta", ms=13,
                        label="guard: ACCEPTED, NOT BOUNDED" if bad.any() else None)
                labels.append("%s, %s" % (series, k.replace("guard_", "guard at ")))
                L = [s[3] for s in summary if s[0] == sweep and s[1] == series and s[2] == k][0]
                if L["first_refused"] is not None:
                    ax.plot([between(L["last_accepted"], L["first_refused"])] * 2, [y - 0.4, y + 0.4], "-", color="tab:blue", lw=2.5,
                            label="refusal line" if y == 1 else None)
            L = [s[3] for s in summary if s[0] == sweep and s[1] == series][0]
            if L["first_blown"] is not None:
                ax.plot([between(L["last_bounded"], L["first_blown"])] * 2, [bottom - 0.4, y + 0.4], "--", color="tab:red", lw=1.5,
                        label="blow-up line (first not bounded)" if bottom == 0 else None)
            y += 1
            energy = np.clip([r["energy_ratio"] if np.isfinite(r["energy_ratio"]) else 1e6 for r in mine], 1e-6, 1e6)
            overlap = np.clip([r["max_overlap_r"] if np.isfinite(r["max_overlap_r"]) else 1e6 for r in mine],
                              1e-6, 1e6)
            line, = ax2.plot(x, energy, "o-", ms=4, lw=1, label="%s: energy / available" % series)
            ax2.plot(x, overlap, "s", ms=3, mfc="none", color=line.get_color(), label="%s: max overlap / r" % series)
            ax2.plot(x[blown], energy[blown], "x", color="tab:red", ms=8, mew=1.5,
                     label="not bounded (stopped runs: rows and outputs before the stop)" if y == len(keys) + 1
                     else None)
        ax.set_yticks(range(len(labels)))
        ax.set_yticklabels(labels, fontsize=7)
        ax.set_ylim(-0.7, len(labels) - 0.3)
        ax.set_xscale("log")
        ax.set_title(titles[sweep], fontsize=9)
        ax.grid(alpha=0.3, axis="x")
        ax.legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.0, 1.0))
        ax2.axhline(ENERGY_FACTOR, color="k", lw=0.8)
        ax2.axhline(OVERLAP_LIMIT, color="k", lw=0.8, ls=":")
        ax2.set_xscale("log")
        ax2.set_yscale("log")
        ax2.set_ylim(1e-6, 2e6)
        ax2.set_title("without the guard: largest energy / available (limit %g), overlap / r (limit %g)"
                      % (ENERGY_FACTOR, OVERLAP_LIMIT), fontsize=8)
        ax2.legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.0, 1.0))
        ax2.grid(alpha=0.3)
        if sweep == "size":
            ax.invert_xaxis()
            ax2.invert_xaxis()
    return plotlib.save(fig, os.path.join(out, "stability.png"))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tsunagi", required=True, help="path of the tsunagi executable")
    parser.add_argument("--work", required=True, help="scratch folder (created); a subfolder per run")
    parser.add_argument("--out", default=None, help="folder for stability.csv/.md/.png (default --work)")
    parser.add_argument("--sweeps", default="dem,interval,size", help="which sweeps (comma-separated)")
    parser.add_argument("--timeout", type=float, default=180.0, help="per run, s")
    args = parser.parse_args()
    args.tsunagi = os.path.abspath(args.tsunagi)
    args.work = os.path.abspath(args.work)
    out = os.path.abspath(args.out or args.work)
    os.makedirs(args.work, exist_ok=True)
    os.makedirs(out, exist_ok=True)
    started = time.monotonic()
    runner = Runner(args)
    rows = []
    for sweep in args.sweeps.split(","):
        rows += {"dem": sweep_dem, "interval": sweep_interval, "size": sweep_size}[sweep](runner)
    summary = write_outputs(rows, out)
    print("plot: %s" % plot(rows, summary, out))
    print()
    print("Refusal line against blow-up line (knob values; margin = first not bounded / most dangerous accepted, "
          "in the direction of danger; > 1: refused first)")
    failed = []
    differ = [r for r in rows for k in guard_keys(r["sweep"]) if r.get(k + "_same_as_unguarded") is False]
    for sweep, series, k, L in summary:
        print("  %-9s %-24s %-10s accepted up to %-8s refused from %-8s bounded up to %-8s not from %-8s "
              "margin %-6s dt/limit: bounded up to %-6s not from %s" % (
                  sweep, series, k, fmt(L["last_accepted"]), fmt(L["first_refused"]), fmt(L["last_bounded"]),
                  fmt(L["first_blown"]), fmt(L["margin"]), fmt(L["bounded_over"]), fmt(L["blown_over"])))
        for r in L["accepted_blown"]:
            failed.append("%s %s %s = %g: accepted by %s, not bounded (%s)" % (sweep, series, r["knob"], r["value"], k,
                                                                        r[k]))
    print("%d runs, %.0f s of tsunagi, %.0f s in all; outputs in %s" % (runner.count, runner.wall,
                                                                      time.monotonic() - started, out))
    for r in differ:
        print("NOTE: %s %s %g: the accepted guarded run's monitor.csv differs from the unguarded run's"
              % (r["sweep"], r["series"], r["value"]))
    if failed:
        print("FAILED: runs the guard accepts blow up or fail:\n  " + "\n  ".join(failed))
        return 1
    print("PASSED: no run the guard accepts blows up or fails")
    return 0


if __name__ == "__main__":
    sys.exit(main())
