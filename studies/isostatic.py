#!/usr/bin/python3
"""The Green function near the frictional isostatic point (issue 11 §4; examples/paper/isostatic.md).

For each preparation friction mu_prep it runs `granwave green` on the default scene (N = 2500,
L ~ 20 l, p = 2e3 N/m) with packing.friction = mu_prep, run.friction = max(mu_prep, 0.3) (the
paper's 0.3 at least; a larger cap keeps every prepared spring inside it, so the reference stays in
equilibrium) and run.method = "hybrid" (the transient up to the reflected events, then the static
solve), R realisations each, then gathers per realisation Z, phi, W/|y|, the reduced chi^2 of the
joint elastic / parabolic / hyperbolic fits of sigma_yy below the force, the wave speed and the A
and B times at the probes, and writes OUT/isostatic.json and the figures OUT/isostatic_*.png.
Re-running resumes: `granwave green` skips the realisations already made.

  /usr/bin/python3 studies/isostatic.py [--mu 0,0.1,0.3,1,1e6] [--realizations 8] [--out DIR]
"""
import argparse
import json
import math
import os
import resource
import subprocess
import sys

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def mean_err(values):
    """Mean, standard deviation and standard error of the finite values, and their count."""
    v = np.array([x for x in values if x is not None and math.isfinite(x)], dtype=float)
    if len(v) == 0:
        return {"mean": None, "std": None, "err": None, "n": 0}
    sd = float(np.std(v, ddof=1)) if len(v) > 1 else None
    return {"mean": float(np.mean(v)), "std": sd, "err": sd / math.sqrt(len(v)) if sd is not None else None,
            "n": int(len(v))}


def event_times(summary, kind):
    """The offline time [s] of event `kind` at each probe (None where there is none)."""
    out = []
    for p in summary.get("waves", {}).get("probes", []):
        t = None
        for e in p.get("events", []):
            if e.get("kind") == kind:
                t = e.get("offline_time_s")
        out.append(t)
    return out


def joint_chi2(summary, model):
    j = summary.get("fits", {}).get("below", {}).get("joint", {}).get(model, {})
    return j.get("reduced_chi2")


def gather(mu_dir, realizations):
    rows = []
    for k in range(realizations):
        d = os.path.join(mu_dir, "realization_%d" % k)
        try:
            s = json.load(open(os.path.join(d, "summary.json")))
        except (OSError, ValueError):
            continue
        with h5py.File(os.path.join(d, "packing.h5"), "r") as f:
            st = {name: float(f["stats/" + name][()]) for name in ("z", "phi", "pressure", "mean_force",
                                                                     "max_residual_relative", "rattlers")}
            st["sliding_fraction"] = float(f["stats/sliding_fraction"][()]) if "stats/sliding_fraction" in f else 0.0
            st["torque_residual"] = (float(f["stats/max_torque_residual_relative"][()])
                                     if "stats/max_torque_residual_relative" in f else 0.0)
        w = s.get("waves", {})
        rows.append({
            "realization": k, **st,
            "width_slope_below": s.get("statics", {}).get("width_slope_below"),
            "chi2_elastic": joint_chi2(s, "elastic"),
            "chi2_parabolic": joint_chi2(s, "parabolic"),
            "chi2_hyperbolic": joint_chi2(s, "hyperbolic"),
            "speed_front_m_per_s": w.get("speed_front_m_per_s"),
            "speed_correlation_m_per_s": w.get("speed_correlation_m_per_s"),
            "A_s": event_times(s, "A"), "B_s": event_times(s, "B"),
            "probe_distance_m": [p.get("distance_m") for p in w.get("probes", [])],
        })
    return rows


def fluctuation(mu_dir, n):
    """The realisation-to-realisation scatter of sigma_yy below the force relative to the mean
    field: per row, the standard deviation (sqrt(n) x the standard error) averaged over x, over the
    peak of |mean sigma_yy|; averaged over the rows below the force. None without the average."""
    try:
        with h5py.File(os.path.join(mu_dir, "analysis.h5"), "r") as f:
            y = f["statics/y"][()]
            s = f["statics/sigma_yy"][()]
            e = f["statics/sigma_yy_error"][()]
    except (OSError, KeyError):
        return None
    below = y < 0
    ratio = math.sqrt(n) * e[below].mean(axis=1) / np.abs(s[below]).max(axis=1)
    return float(ratio.mean())


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--mu", default="0,0.1,0.3,1,1e6", help="preparation frictions mu_prep (1e6 = no sliding)")
    ap.add_argument("--realizations", type=int, default=8)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=os.path.join(ROOT, "outputs", "isostatic"))
    ap.add_argument("--granwave", default=os.path.join(ROOT, "build", "granwave"))
    ap.add_argument("--no-run", action="store_true", help="only gather what exists and plot")
    a = ap.parse_args()
    mus = [float(m) for m in a.mu.split(",")]
    os.makedirs(a.out, exist_ok=True)
    result = {"scene": "scenes/default.toml", "pressure_N_per_m": 2e3, "realizations": a.realizations, "mu": []}
    for mu in mus:
        mu_dir = os.path.join(a.out, "mu_%g" % mu)
        mu_run = max(mu, 0.3)
        cpu = None
        if not a.no_run:
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            cmd = [a.granwave, "green", os.path.join(ROOT, "scenes", "default.toml"),
                   "--set", "packing.friction=%g" % mu, "--set", "run.friction=%g" % mu_run,
                   "--set", 'run.method="hybrid"', "--set", "probes.snapshot_every=0",
                   "--realizations", str(a.realizations), "--jobs", str(a.jobs), "--out", mu_dir, "--quiet"]
            print("isostatic:", " ".join(cmd), flush=True)
            env = dict(os.environ, OMP_WAIT_POLICY="PASSIVE")
            r = subprocess.run(cmd, env=env)
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
            if r.returncode != 0:
                print("isostatic: granwave green failed for mu_prep = %g (exit %d)" % (mu, r.returncode),
                      file=sys.stderr)
        rows = gather(mu_dir, a.realizations)
        eta = fluctuation(mu_dir, len(rows))
        ens = {}
        try:
            ens = json.load(open(os.path.join(mu_dir, "summary.json")))
        except (OSError, ValueError):
            pass
        agg = {key: mean_err([r[key] for r in rows]) for key in
               ("z", "phi", "sliding_fraction", "width_slope_below", "chi2_elastic", "chi2_parabolic",
                "chi2_hyperbolic", "speed_front_m_per_s", "speed_correlation_m_per_s")}
        nprobe = max((len(r["A_s"]) for r in rows), default=0)
        agg["A_s"] = [mean_err([r["A_s"][i] for r in rows if i < len(r["A_s"])]) for i in range(nprobe)]
        agg["B_s"] = [mean_err([r["B_s"][i] for r in rows if i < len(r["B_s"])]) for i in range(nprobe)]
        result["mu"].append({
            "mu_prep": mu, "mu_run": mu_run, "cpu_seconds": cpu, "rows": rows, "stats": agg,
            "mean_field": {
                "width_slope_below": ens.get("statics", {}).get("width_slope_below"),
                "width_slope_below_error": ens.get("statics", {}).get("width_slope_below_error"),
                "chi2_elastic": joint_chi2(ens, "elastic"), "chi2_parabolic": joint_chi2(ens, "parabolic"),
                "chi2_hyperbolic": joint_chi2(ens, "hyperbolic"),
                "best": ens.get("fits", {}).get("below", {}).get("best"),
                "elastic_reference_width_slope": (ens.get("elastic", {}).get("references", {})
                                                  .get("strip_rough", {}).get("width_slope_below")),
                "elastic_rms_yy": ens.get("elastic", {}).get("references", {}).get("strip_rough", {}).get("rms_yy"),
                "fluctuation": eta,
            },
        })
        print("isostatic: mu_prep = %g: %d realisations, Z = %s, W/y = %s, cpu %s s" % (
            mu, len(rows), agg["z"]["mean"], agg["width_slope_below"]["mean"], cpu), flush=True)
    json.dump(result, open(os.path.join(a.out, "isostatic.json"), "w"), indent=1)
    open(os.path.join(a.out, "isostatic_table.md"), "w").write(table(result))
    plot(result, a.out)


def table(result):
    """Markdown tables of the per-mu results: mean ± standard error over the realisations."""
    def pm(st, scale=1.0, digits=3):
        if st["mean"] is None:
            return "–"
        if st["err"] is None:
            return "%.*g" % (digits, st["mean"] * scale)
        return "%.*g ± %.2g" % (digits, st["mean"] * scale, st["err"] * scale)

    def g(v, digits=3):
        return "–" if v is None else "%.*g" % (digits, v)

    lines = ["| μ_prep | μ_run | R | Z | Z − 3 | φ | at the cap | W/\|y\| (realisations) | W/\|y\| (mean field) | "
             "χ²_r elastic | χ²_r parabolic | χ²_r hyperbolic | scatter / peak | ‖mean − elastic‖/‖elastic‖ | "
             "c (front) [m/s] | CPU [s] |", "|" + "---|" * 16]
    for m in result["mu"]:
        st, mf = m["stats"], m["mean_field"]
        z = st["z"]
        lines.append("| %s | %s | %d | %s | %s | %s | %s | %s | %s ± %s | %s | %s | %s | %s | %s | %s | %s |" % (
            "∞ (1e6)" if m["mu_prep"] >= 1e5 else "%g" % m["mu_prep"], "%g" % m["mu_run"], z["n"], pm(z),
            "–" if z["mean"] is None else "%.3g" % (z["mean"] - 3.0), pm(st["phi"], digits=4),
            pm(st["sliding_fraction"], 100.0, 2) + " %", pm(st["width_slope_below"]),
            g(mf["width_slope_below"]), g(mf["width_slope_below_error"], 2), g(mf["chi2_elastic"]),
            g(mf["chi2_parabolic"]), g(mf["chi2_hyperbolic"]), g(mf["fluctuation"], 2), g(mf["elastic_rms_yy"], 2),
            pm(st["speed_front_m_per_s"], digits=4), "–" if m["cpu_seconds"] is None else "%.0f" % m["cpu_seconds"]))
    lines += ["", "| μ_prep | " + " | ".join("A at %.2g mm [µs]" % (d * 1e3) for d in
                                            (result["mu"][0]["rows"][0]["probe_distance_m"]
                                             if result["mu"] and result["mu"][0]["rows"] else [])) + " | " +
              " | ".join("B at probe %d [µs]" % (i + 1) for i in range(len(result["mu"][0]["stats"]["B_s"])
                                                                     if result["mu"] else 0)) + " |"]
    n = len(result["mu"][0]["stats"]["A_s"]) if result["mu"] else 0
    lines.append("|" + "---|" * (1 + 2 * n))
    for m in result["mu"]:
        lines.append("| %s | %s | %s |" % (
            "∞" if m["mu_prep"] >= 1e5 else "%g" % m["mu_prep"],
            " | ".join(pm(s, 1e6) for s in m["stats"]["A_s"]), " | ".join(pm(s, 1e6) for s in m["stats"]["B_s"])))
    return "\n".join(lines) + "\n"


def plot(result, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    ms = [m for m in result["mu"] if m["stats"]["z"]["n"] > 0]
    if not ms:
        return
    dz = [m["stats"]["z"]["mean"] - 3.0 for m in ms]
    dze = [m["stats"]["z"]["err"] or 0.0 for m in ms]
    labels = ["%g" % m["mu_prep"] if m["mu_prep"] < 1e5 else "inf" for m in ms]

    def panel(ax, key, ylabel, log=False):
        y = [m["stats"][key]["mean"] for m in ms]
        ye = [m["stats"][key]["err"] or 0.0 for m in ms]
        sd = [m["stats"][key]["std"] or 0.0 for m in ms]
        ok = [v is not None for v in y]
        xs = [d for d, o in zip(dz, ok) if o]
        ax.errorbar(xs, [v for v in y if v is not None], xerr=[e for e, o in zip(dze, ok) if o],
                    yerr=[e for e, o in zip(ye, ok) if o], fmt="o", capsize=3, label="mean ± std. error")
        ax.errorbar(xs, [v for v in y if v is not None], yerr=[e for e, o in zip(sd, ok) if o], fmt="none",
                    ecolor="0.7", capsize=0, lw=6, alpha=0.5, label="± std. dev. (realisations)")
        for x, v, l in zip(xs, [v for v in y if v is not None], [l for l, o in zip(labels, ok) if o]):
            ax.annotate("μ=" + l, (x, v), textcoords="offset points", xytext=(4, 4), fontsize=7)
        ax.set_xlabel("Z − Z_c (Z_c = 3)")
        ax.set_ylabel(ylabel)
        if log:
            ax.set_yscale("log")
        ax.grid(alpha=0.3)

    fig, axes = plt.subplots(2, 2, figsize=(10, 8))
    panel(axes[0][0], "width_slope_below", "W/|y| below the force [–]")
    mf = [m["mean_field"] for m in ms]
    w = [(d, f["width_slope_below"], f["width_slope_below_error"] or 0.0) for d, f in zip(dz, mf)
         if f["width_slope_below"] is not None]
    if w:
        axes[0][0].errorbar([p[0] for p in w], [p[1] for p in w], yerr=[p[2] for p in w], fmt="D", color="C3",
                            capsize=3, label="of the mean field")
    ref = [f["elastic_reference_width_slope"] for f in mf if f["elastic_reference_width_slope"] is not None]
    if ref:
        axes[0][0].axhline(np.mean(ref), color="k", ls="--", lw=1, label="elastic strip (rough walls)")
    axes[0][0].legend(fontsize=7)
    ax = axes[0][1]
    for model, mk in (("elastic", "o"), ("parabolic", "s"), ("hyperbolic", "^")):
        pts = [(d, f["chi2_" + model]) for d, f in zip(dz, mf) if f["chi2_" + model] is not None]
        ax.plot([p[0] for p in pts], [p[1] for p in pts], mk + "-", label=model)
    ax.set_yscale("log")
    ax.set_xlabel("Z − Z_c (Z_c = 3)")
    ax.set_ylabel("reduced χ² of the joint fit of the mean σ_yy below")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax = axes[1][0]
    pts = [(d, f["fluctuation"], f["elastic_rms_yy"]) for d, f in zip(dz, mf) if f["fluctuation"] is not None]
    ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label="scatter between realisations / peak")
    ax.plot([p[0] for p in pts], [p[2] for p in pts], "s-", label="‖mean − elastic strip‖ / ‖elastic‖")
    ax.set_xlabel("Z − Z_c (Z_c = 3)")
    ax.set_ylabel("relative size [–]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    panel(axes[1][1], "speed_front_m_per_s", "wave speed (front arrivals) [m/s]")
    fig.suptitle("Green function against Z − Z_c, N = 2500, p = 2·10³ N/m, %d realisations per μ_prep"
                 % result["realizations"])
    fig.tight_layout()
    fig.savefig(os.path.join(out, "isostatic_green.png"), dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for m, l in zip(ms, labels):
        d = [r for r in m["rows"]][0]["probe_distance_m"] if m["rows"] else []
        for key, mk in (("A_s", "o"), ("B_s", "s")):
            t = [s["mean"] for s in m["stats"][key]]
            te = [s["err"] or 0.0 for s in m["stats"][key]]
            pts = [(x, v, e) for x, v, e in zip(d, t, te) if x is not None and v is not None]
            if pts:
                ax[0 if key == "A_s" else 1].errorbar([p[0] * 1e3 for p in pts], [p[1] * 1e6 for p in pts],
                                                      yerr=[p[2] * 1e6 for p in pts], fmt=mk + "-", capsize=3,
                                                      label="μ_prep=" + l)
    for a, name in zip(ax, ("A", "B")):
        a.set_xlabel("probe distance from the force [mm]")
        a.set_ylabel("%s time [µs]" % name)
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "isostatic_transient.png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()
