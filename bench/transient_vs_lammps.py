#!/usr/bin/python3
"""granwave run against LAMMPS on the same transient, side by side in one run.

    bench/transient_vs_lammps.py --packing P.h5|P.csv [--scene S.toml] [--steps 10000]
        [--threads 1,2] [--repeat 3] [--mu 0.3] [--damping 6.5e4] [--timestep DT]
        [--granwave build/granwave] [--lmp lmp] [--work DIR] [--granwave-args "..."]

The granwave side is the real command, `granwave run` (method dynamic, probes at the scene's
settings, snapshots and checkpoints off, equilibrium detection off so both codes do the same
number of steps). A first short run gives the timestep, the loaded grain and the point force
[N]; the LAMMPS side (Debian `lmp`, pair gran/hertz/history) then gets the same packing, dt,
damping and force through the mapping of bench/README.md ("The mapping", and
../shared/lammps/in.transient): k_n = C_n/3, k_t = C_t, walls frozen, -gamma m v as 0.7 from
`fix viscous` and 0.3 from `fix langevin` at T = 0, -gamma I omega from langevin's `omega yes`.
LAMMPS with P "cores" is P MPI ranks (the Debian build has no OPENMP package).

Runs are interleaved (granwave 1, LAMMPS 1, granwave 2, LAMMPS 2, then again), whole-process
wall times are taken for both, and LAMMPS's own "Loop time" too. Printed: medians and ranges,
grain-steps per second, the ratios, and the load before and after every run. Nothing asserts.
Needs numpy and h5py (Debian python3-h5py, in scripts/setup.sh) for .h5 packings.
"""
import argparse
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def load():
    with open("/proc/loadavg") as f:
        return " ".join(f.read().split()[:3])


def read_packing(path):
    """Grains (x, y, radius [m], is_wall, mass [kg] or None) and the box [m] of a packing file."""
    if path.endswith(".h5"):
        import h5py
        with h5py.File(path, "r") as f:
            g = f["grains"]
            box = [float(v) for v in f["box"][()]]
            return dict(x=list(g["x"][()]), y=list(g["y"][()]), r=list(g["radius"][()]),
                        wall=[int(v) for v in g["is_wall"][()]], mass=list(g["mass"][()]),
                        lx=box[0], ly=box[1])
    with open(path) as f:
        first = f.readline()
        m = re.search(r"Lx=([^ ]+) +Ly=([^ ]+)", first)
        if not m:
            sys.exit(f"{path}:1: expected '# box Lx=<m> Ly=<m>'")
        header = f.readline().strip().split(",")
        rows = [line.strip().split(",") for line in f if line.strip()]
    col = {h: k for k, h in enumerate(header)}
    x = [float(r[col["x"]]) for r in rows]
    return dict(x=x, y=[float(r[col["y"]]) for r in rows], r=[float(r[col["radius"]]) for r in rows],
                wall=[int(float(r[col["is_wall"]])) if "is_wall" in col else 0 for r in rows], mass=None,
                lx=float(m.group(1)), ly=float(m.group(2)))


def scene_value(scene, key, default):
    """A number from the scene file (section.key), for the material constants."""
    section, name = key.split(".")
    current = ""
    with open(scene) as f:
        for line in f:
            line = line.split("#")[0].strip()
            if line.startswith("["):
                current = line.strip("[]").strip()
            elif "=" in line and current == section and line.split("=")[0].strip() == name:
                return float(line.split("=")[1])
    return default


def run_attrs(path):
    import h5py
    with h5py.File(path, "r") as f:
        a = dict(f.attrs)
    def get(*names):
        for n in names:
            if n in a:
                return float(a[n])
        raise KeyError(f"{path}: none of {names}")
    return dict(dt=get("timestep_s", "timestep"), grain=int(get("force_grain")),
                fx=get("force_x_N", "force_x"), fy=get("force_y_N", "force_y"))


def write_lammps(work, pk, dt, force, mu, gamma, G, nu, rho, steps):
    """reference.data and in.transient for LAMMPS: types 1/2 small/large mobile, 3/4 walls."""
    radii = sorted(set(pk["r"]))
    if len(radii) != 2:
        sys.exit(f"the packing has {len(radii)} distinct radii: the LAMMPS damping mapping "
                 "(fix viscous scales per type) needs a bidisperse packing")
    rs, rl = radii
    n = len(pk["x"])
    with open(os.path.join(work, "reference.data"), "w") as f:
        f.write(f"granwave packing for LAMMPS (SI), {n} grains\n\n{n} atoms\n4 atom types\n\n")
        f.write(f"0 {pk['lx']:.17g} xlo xhi\n0 {pk['ly']:.17g} ylo yhi\n-0.001 0.001 zlo zhi\n\nAtoms # sphere\n\n")
        for a in range(n):
            t = (1 if pk["r"][a] == rs else 2) + (2 if pk["wall"][a] else 0)
            dens = rho if pk["mass"] is None else pk["mass"][a] / (4.0 / 3.0 * math.pi * pk["r"][a] ** 3)
            f.write(f"{a + 1} {t} {2 * pk['r'][a]:.17g} {dens:.17g} {pk['x'][a]:.17g} {pk['y'][a]:.17g} 0\n")
    cn, ct = 4 * G / (1 - nu), 4 * G / (2 - nu)
    ms, ml = 4 / 3 * math.pi * rs ** 3 * rho, 4 / 3 * math.pi * rl ** 3 * rho
    skin = 0.3 * rs  # granwave's default neighbour skin, 0.3 R_min
    text = f"""# generated by bench/transient_vs_lammps.py: the transient of granwave run, same physics
units           si
dimension       2
atom_style      sphere
boundary        p f p
atom_modify     map array
comm_modify     vel yes
newton          on
read_data       reference.data
group           wall type 3 4
group           mobile type 1 2
group           pert id {force['grain'] + 1}
velocity        all set 0.0 0.0 0.0
neighbor        {skin:.17g} bin
neigh_modify    delay 0 every 1 check yes exclude group wall wall
# k_n = C_n/3, k_t = C_t (half-overlap law of DESIGN 3), no contact damping, xmu = mu_f
pair_style      gran/hertz/history {cn / 3:.17g} {ct:.17g} 0.0 0.0 {mu:.17g} 0
pair_coeff      * *
timestep        {dt:.17g}
fix             1 mobile nve/sphere
fix             2 all enforce2d
# -gamma m v: 0.7 from viscous (per-type scale for the mass), 0.3 from langevin at T = 0;
# -gamma I omega from langevin omega (torque -(10/3) I omega / t_period)
fix             3 mobile viscous {0.7 * gamma * ms:.17g} scale 2 {ml / ms:.17g}
fix             4 mobile langevin 0.0 0.0 {10.0 / 3.0 / gamma:.17g} 12345 omega yes
fix             5 pert addforce {force['fx']:.17g} {force['fy']:.17g} 0.0
thermo          1000
run             {steps}
"""
    with open(os.path.join(work, "in.transient"), "w") as f:
        f.write(text)


def timed(cmd, env=None, cwd=None, log=None):
    before = load()
    t0 = time.monotonic()
    with open(log or os.devnull, "w") as out:
        rc = subprocess.call(cmd, env=env, cwd=cwd, stdout=out, stderr=subprocess.STDOUT)
    wall = time.monotonic() - t0
    if rc != 0:
        sys.exit(f"failed (exit {rc}): {' '.join(cmd)}" + (f"; see {log}" if log else ""))
    return wall, before, load()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--packing", required=True, help="packing.h5 or packing.csv (any granwave packing with walls)")
    ap.add_argument("--scene", default=os.path.join(ROOT, "scenes/paper/p2e3.toml"), help="scene for granwave run")
    ap.add_argument("--steps", type=int, default=10000, help="timesteps of each run [1]")
    ap.add_argument("--threads", default="1,2", help="cores: granwave OpenMP threads, LAMMPS MPI ranks")
    ap.add_argument("--repeat", type=int, default=3, help="interleaved repetitions (medians of these)")
    ap.add_argument("--mu", type=float, default=0.3, help="friction coefficient mu_f [1]")
    ap.add_argument("--damping", type=float, default=6.5e4, help="gamma on translation and rotation [1/s]")
    ap.add_argument("--timestep", type=float, default=0.0, help="dt [s]; 0 = granwave's (run.dt_safety)")
    ap.add_argument("--granwave", default=os.path.join(ROOT, "build/granwave"))
    ap.add_argument("--lmp", default="lmp")
    ap.add_argument("--work", default="/tmp/granwave-vs-lammps")
    ap.add_argument("--granwave-args", default="", help="extra arguments for granwave run (e.g. --set ...)")
    a = ap.parse_args()
    for exe in (a.granwave, a.lmp):
        if not shutil.which(exe):
            sys.exit(f"{exe}: not found (LAMMPS: apt-get install lammps openmpi-bin)")
    cores = [int(t) for t in a.threads.split(",")]
    if max(cores) > 1 and not shutil.which("mpirun"):
        sys.exit("mpirun not found: LAMMPS on more than one core needs Open MPI (apt-get install openmpi-bin)")
    os.makedirs(a.work, exist_ok=True)
    packing = os.path.abspath(a.packing)
    pk = read_packing(packing)
    G = scene_value(a.scene, "material.shear_modulus", 29e9)
    nu = scene_value(a.scene, "material.poisson_ratio", 0.2)
    rho = scene_value(a.scene, "material.density", 2500.0)

    base = [a.granwave, "run", a.scene, "--packing", packing, "--quiet",
            "--set", "run.method=\"dynamic\"", "--set", f"run.friction={a.mu!r}",
            "--set", f"run.damping={a.damping!r}", "--set", f"run.damping_rot={a.damping!r}",
            "--set", "probes.snapshot_every=0", "--set", "run.checkpoint_every=0",
            "--set", "run.residual_tolerance=1e-300", "--set", "run.kinetic_tolerance=1e-300"]
    if a.timestep > 0:
        base += ["--set", f"run.timestep={a.timestep!r}"]
    base += a.granwave_args.split()

    # The timestep, loaded grain and force, from a short granwave run.
    probe = os.path.join(a.work, "probe")
    shutil.rmtree(probe, ignore_errors=True)
    timed(base + ["--out", probe, "--threads", "1", "--set", "run.max_time=1e-12"], log=probe + ".log")
    force = run_attrs(os.path.join(probe, "run.h5"))
    dt = force["dt"]
    write_lammps(a.work, pk, dt, force, a.mu, a.damping, G, nu, rho, a.steps)
    max_time = (a.steps - 0.5) * dt  # granwave runs ceil(max_time / dt) steps
    n = len(pk["x"])
    print(f"packing {packing}: N = {n} grains, {sum(pk['wall'])} in walls; dt = {dt:.4g} s, "
          f"gamma = {a.damping:.4g} 1/s, mu = {a.mu}, point force ({force['fx']:.4g}, {force['fy']:.4g}) N "
          f"on grain {force['grain']}; {a.steps} steps per run, {a.repeat} interleaved repetitions")
    print(f"machine: {os.cpu_count()} cores; load at start {load()}")

    results = {}  # (code, cores) -> list of (wall, loop)
    for rep in range(a.repeat):
        for c in cores:
            out = os.path.join(a.work, f"gw{c}")
            shutil.rmtree(out, ignore_errors=True)
            env = dict(os.environ, OMP_NUM_THREADS=str(c))
            cmd = base + ["--out", out, "--threads", str(c), "--set", f"run.max_time={max_time!r}"]
            wall, l0, l1 = timed(cmd, env=env, log=out + ".log")
            results.setdefault(("granwave", c), []).append((wall, None))
            print(f"  rep {rep + 1} granwave {c} thread(s): {wall:8.2f} s wall   load {l0} -> {l1}", flush=True)

            log = os.path.join(a.work, f"lammps{c}.log")
            lmp = [a.lmp, "-in", "in.transient", "-log", log, "-screen", "none", "-nocite"]
            if c > 1:
                lmp = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(c)] + lmp
            wall, l0, l1 = timed(lmp, cwd=a.work)
            with open(log) as f:
                loops = re.findall(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps", f.read())
            if not loops or int(loops[-1][2]) != a.steps:
                sys.exit(f"{log}: no 'Loop time' for {a.steps} steps")
            results.setdefault(("LAMMPS", c), []).append((wall, float(loops[-1][0])))
            print(f"  rep {rep + 1} LAMMPS   {c} rank(s):   {wall:8.2f} s wall, {float(loops[-1][0]):.2f} s loop"
                  f"   load {l0} -> {l1}", flush=True)

    med = {k: statistics.median(w for w, _ in v) for k, v in results.items()}
    rng = {k: (min(w for w, _ in v), max(w for w, _ in v)) for k, v in results.items()}
    print(f"\n| code | cores | wall [s] median (min-max) | LAMMPS loop [s] | grain-steps/s (wall) |")
    print("|---|---|---|---|---|")
    for (code, c), v in sorted(results.items()):
        loop = statistics.median(l for _, l in v) if v[0][1] is not None else None
        print(f"| {code} | {c} | {med[code, c]:.2f} ({rng[code, c][0]:.2f}-{rng[code, c][1]:.2f}) | "
              f"{'%.2f' % loop if loop else '-'} | {n * a.steps / med[code, c]:.3g} |")
    print()
    for c in cores:
        ratios = [l[0] / g[0] for g, l in zip(results["granwave", c], results["LAMMPS", c])]
        print(f"granwave / LAMMPS speed on {c} core(s), pair by pair: median {statistics.median(ratios):.2f}x "
              f"(min {min(ratios):.2f}, max {max(ratios):.2f})")
    if 1 in cores:
        for c in cores:
            if c == 1:
                continue
            for code in ("granwave", "LAMMPS"):
                s = [one[0] / many[0] for one, many in zip(results[code, 1], results[code, c])]
                print(f"{code} speed-up from 1 to {c} cores, pair by pair: median {statistics.median(s):.2f}x "
                      f"(min {min(s):.2f}, max {max(s):.2f})")
    print(f"load at end {load()}")


if __name__ == "__main__":
    main()
