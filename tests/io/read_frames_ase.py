"""Reads the frames `granwave export` writes of a run's grain snapshots with ASE, as an OVITO or
ASE user's script does, and compares them with run.h5 read with h5py.

    /usr/bin/python3 tests/io/read_frames_ase.py RUN.h5 RUN.dump RUN.xyz

Exits 0 and prints OK when: ASE's LAMMPS dump reader (format lammps-dump-text) and its extended
XYZ reader (format extxyz) each see one frame per grain snapshot of run.h5, N grains in each; the
positions of every frame are run.h5's /grain_snapshots/position (17 significant digits: the same
doubles); the extended XYZ frames carry Time and step and the cell of /box; the dump's ITEM: TIME
lines are /grain_snapshots/time and its velocities /grain_snapshots/velocity. Prints what failed
and exits 1 otherwise.
"""
import sys

import ase.io
import h5py
import numpy as np


def main(h5_path, dump_path, xyz_path):
    f = h5py.File(h5_path, "r")
    g = f["grain_snapshots"]
    time, step = g["time"][()], g["step"][()]
    position, velocity = g["position"][()], g["velocity"][()]
    displacement, force_change = g["displacement"][()], g["force_change"][()]
    box = f["box"][()]
    frames, n = position.shape[0], position.shape[1]
    problems = []

    def need(cond, what):
        if not cond:
            problems.append(what)

    dump = ase.io.read(dump_path, index=":", format="lammps-dump-text")
    need(len(dump) == frames, f"ASE reads {len(dump)} dump frames, run.h5 holds {frames} grain snapshots")
    # ASE gives LAMMPS "metal" units by default: distances unchanged (Å = 1), velocities not.
    si = ase.io.read(dump_path, index=":", format="lammps-dump-text", units="si")
    for k, atoms in enumerate(dump[:frames]):
        need(len(atoms) == n, f"dump frame {k}: {len(atoms)} atoms, not {n}")
        if len(atoms) == n:
            need(np.array_equal(atoms.positions[:, :2], position[k]), f"dump frame {k}: positions differ from run.h5")
            need(np.all(atoms.positions[:, 2] == 0), f"dump frame {k}: z is not 0")
        # In SI, ASE's velocities are m/s times its unit of velocity (Å / (Å sqrt(u/eV))).
        v = si[k].get_velocities()[:, :2] / (ase.units.m / ase.units.s)
        need(np.allclose(v, velocity[k], rtol=1e-12, atol=0), f"dump frame {k}: velocities differ from run.h5")
    lines = open(dump_path).read().splitlines()
    times = [float(lines[i + 1]) for i, line in enumerate(lines) if line == "ITEM: TIME"]
    need(np.array_equal(times, time), f"dump ITEM: TIME {times[:3]}... differ from /grain_snapshots/time {time[:3]}...")

    xyz = ase.io.read(xyz_path, index=":", format="extxyz")
    need(len(xyz) == frames, f"ASE reads {len(xyz)} extxyz frames, run.h5 holds {frames} grain snapshots")
    for k, atoms in enumerate(xyz[:frames]):
        need(len(atoms) == n, f"xyz frame {k}: {len(atoms)} atoms, not {n}")
        need(atoms.info.get("Time") == time[k], f"xyz frame {k}: Time {atoms.info.get('Time')} is not {time[k]}")
        need(atoms.info.get("step") == step[k], f"xyz frame {k}: step {atoms.info.get('step')} is not {step[k]}")
        need(atoms.cell[0, 0] == box[0] and atoms.cell[1, 1] == box[1], f"xyz frame {k}: cell is not /box")
        if len(atoms) == n:
            need(np.array_equal(atoms.positions[:, :2], position[k]), f"xyz frame {k}: positions differ from run.h5")
            for name, want in (("disp", displacement), ("velo", velocity), ("force_change", force_change)):
                got = atoms.arrays.get(name)
                need(got is not None and np.array_equal(got[:, :2], want[k]), f"xyz frame {k}: {name} differs from run.h5")
    if problems:
        print("\n".join(problems))
        return 1
    print(f"OK: {frames} frames of {n} grains in both")
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:4]))
