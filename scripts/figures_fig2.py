"""Fig. 2: the coordination number Z and the packing fraction phi against the pressure p, from two
or more packing.h5 files, beside the paper's values."""
import numpy as np
from figures_common import TWO_COLUMN, figure
from paper_values import entry, paper

# The paper's values (scenes/paper/paper_values.json): p [N/m] -> Z, phi; and Z - Z_c ~ p^a.
PAPER_KEYS = ("2e1", "2e2", "2e3")
PAPER_P = np.array([entry("z_" + k)["pressure_N_per_m"] for k in PAPER_KEYS], dtype=float)
PAPER_Z = np.array([paper("z_" + k) for k in PAPER_KEYS])
PAPER_PHI = np.array([paper("phi_" + k) for k in PAPER_KEYS])


def fig2(packings, skipped):
    """The figure of the packings' /stats, else None (fewer than two usable packings)."""
    rows, counted = [], True
    for inp in packings:
        f = inp.f
        if not all(f"stats/{k}" in f for k in ("pressure", "z", "phi")):
            skipped.append(f"{inp.path} in Fig. 2: no /stats/pressure, /stats/z or /stats/phi")
            continue
        # The paper's Z counts its floaters (Fig. 2: Z_c "a little smaller than 4, because of the
        # existence of floaters"): /stats/z_all, over every mobile grain, where the file has it.
        zkey = "stats/z_all" if "stats/z_all" in f else "stats/z"
        counted = counted and zkey == "stats/z_all"
        rows.append((float(f["stats/pressure"][()]), float(f[zkey][()]), float(f["stats/phi"][()])))
    if len(rows) < 2:
        skipped.append(f"Fig. 2 (Z and phi against p): needs two or more packing.h5 files with /stats, got {len(rows)}")
        return None
    rows.sort()
    p, z, phi = (np.array(c) for c in zip(*rows))
    fig = figure(TWO_COLUMN, 2.6)
    az, ap = fig.subplots(1, 2)
    az.semilogx(p, z, "o-", label="granwave" if counted else "granwave (rattlers excluded)")
    az.semilogx(PAPER_P, PAPER_Z, "s", mfc="none", color="0.3", label="paper")
    pp = np.geomspace(min(p.min(), PAPER_P.min()) / 2, max(p.max(), PAPER_P.max()) * 2, 100)
    zc, ex = paper("z_c"), paper("z_exponent")
    a = (PAPER_Z[-1] - zc) / PAPER_P[-1] ** ex
    az.semilogx(pp, zc + a * pp ** ex, ":", color="0.5", label=rf"paper: $Z - {zc:g} \propto p^{{{ex:g}}}$")
    az.axhline(4.0, color="0.8", lw=0.8)
    az.set_xlabel("pressure p [N/m]")
    az.set_ylabel("coordination number Z [1]")
    az.legend()
    az.grid(alpha=0.25, which="both")
    ap.semilogx(p, phi, "o-", label="granwave")
    ap.semilogx(PAPER_P, PAPER_PHI, "s", mfc="none", color="0.3", label="paper")
    ap.set_xlabel("pressure p [N/m]")
    ap.set_ylabel(r"packing fraction $\phi$ [1]")
    ap.legend()
    ap.grid(alpha=0.25, which="both")
    return fig
