"""Fig. 2: the coordination number Z and the packing fraction phi against the pressure p, from two
or more packing.h5 files, beside the paper's values."""
import numpy as np
import matplotlib.pyplot as plt

# The paper's values (DESIGN §3): p [N/m] -> Z, phi; and the fit Z - Zc ~ p^0.27, Zc = 3.8.
PAPER_P = np.array([2e1, 2e2, 2e3])
PAPER_Z = np.array([3.9, 4.1, 4.3])
PAPER_PHI = np.array([0.838, 0.842, 0.860])


def fig2(packings, skipped):
    """The figure of the packings' /stats, else None (fewer than two usable packings)."""
    rows = []
    for inp in packings:
        f = inp.f
        if not all(f"stats/{k}" in f for k in ("pressure", "z", "phi")):
            skipped.append(f"{inp.path} in Fig. 2: no /stats/pressure, /stats/z or /stats/phi")
            continue
        rows.append((float(f["stats/pressure"][()]), float(f["stats/z"][()]), float(f["stats/phi"][()])))
    if len(rows) < 2:
        skipped.append(f"Fig. 2 (Z and phi against p): needs two or more packing.h5 files with /stats, got {len(rows)}")
        return None
    rows.sort()
    p, z, phi = (np.array(c) for c in zip(*rows))
    fig, (az, ap) = plt.subplots(1, 2, figsize=(11, 4.8))
    az.semilogx(p, z, "o-", label="granwave (rattlers excluded)")
    az.semilogx(PAPER_P, PAPER_Z, "s", mfc="none", color="0.3", label="paper")
    pp = np.geomspace(min(p.min(), PAPER_P.min()) / 2, max(p.max(), PAPER_P.max()) * 2, 100)
    a = (4.3 - 3.8) / 2e3 ** 0.27
    az.semilogx(pp, 3.8 + a * pp ** 0.27, ":", color="0.5", label=r"paper: $Z - 3.8 \propto p^{0.27}$")
    az.axhline(4.0, color="0.8", lw=0.8)
    az.set_xlabel("pressure p [N/m]")
    az.set_ylabel("coordination number Z [-]")
    az.legend(fontsize=8)
    az.grid(alpha=0.25, which="both")
    ap.semilogx(p, phi, "o-", label="granwave")
    ap.semilogx(PAPER_P, PAPER_PHI, "s", mfc="none", color="0.3", label="paper")
    ap.set_xlabel("pressure p [N/m]")
    ap.set_ylabel(r"packing fraction $\phi$ [-]")
    ap.legend(fontsize=8)
    ap.grid(alpha=0.25, which="both")
    fig.suptitle(f"coordination and packing fraction against pressure (Fig. 2), {len(rows)} packings")
    fig.tight_layout()
    return fig
