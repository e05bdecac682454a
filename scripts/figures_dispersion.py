"""The dispersion of the waves of an analysis.h5 (analysis/dispersion.h, docs/formats.md): ω(k) of
the longitudinal and the transverse branch over their space-time power, with the long-wavelength
lines c k of the packing's moduli; and the coherent fraction of the field against time at a few
depths, with the decay of the coherent amplitude with depth."""
import numpy as np
import matplotlib.pyplot as plt
from matplotlib.colors import LogNorm
from matplotlib.ticker import FuncFormatter, MaxNLocator

from figures_common import ONE_COLUMN, TWO_COLUMN, attr, column, figure

# (group, power map, moduli speed attribute, subscript, velocity component) of each branch.
BRANCHES = (("longitudinal", "power_l", "moduli_c_l", "L", "v_x"), ("transverse", "power_t", "moduli_c_t", "T", "v_y"))
POINT_FIELDS = ("k", "omega", "omega_error", "resolved")
KHZ = 2e3 * np.pi   # [rad/s] per kHz of f = ω / 2π
DECADES = 3         # the power map shows this many decades below its peak [1]
MARGIN = 1.15       # the frequency axis ends this factor above the highest point or line drawn [1]
DEPTHS = 4          # bands whose coherent fraction is drawn, spread over the depth [1]
MM = 1e3            # [mm/m]
LEGEND_DROP = -0.17  # the top of a dispersion panel's legend, under its axis label [axes height]


def number(obj, name):
    """The attribute `name` as one finite float, else None."""
    if name not in obj.attrs:
        return None
    v = float(np.asarray(obj.attrs[name], dtype=float).ravel()[0])
    return v if np.isfinite(v) else None


def missing_dispersion(inp):
    """What fig_dispersion needs and `inp` lacks, in words; "" when it has all of it."""
    f = inp.f
    if "dispersion" not in f:
        return "no /dispersion (its run recorded no /wavefield)"
    need = ["dispersion/k", "dispersion/omega"] + [f"dispersion/{b[1]}" for b in BRANCHES]
    need += [f"dispersion/{b[0]}/{n}" for b in BRANCHES for n in POINT_FIELDS]
    lacking = [n for n in need if n not in f]
    if lacking:
        return "no /" + ", /".join(lacking)
    shape = (f["dispersion/k"].size, f["dispersion/omega"].size)
    wrong = [f"/dispersion/{b[1]} is {' × '.join(map(str, f['dispersion/' + b[1]].shape))}" for b in BRANCHES
             if f[f"dispersion/{b[1]}"].shape != shape]
    return ", ".join(wrong) + f", not k × omega ({shape[0]} × {shape[1]})" if wrong else ""


def missing_coherence(inp):
    """What fig_coherence needs and `inp` lacks, in words; "" when it has all of it."""
    f = inp.f
    if "coherence" not in f:
        return "no /coherence (its run recorded no /wavefield)"
    lacking = [f"coherence/{n}" for n in ("time", "y", "fraction", "error") if f"coherence/{n}" not in f]
    if lacking:
        return "no /" + ", /".join(lacking)
    shape = (f["coherence/y"].size, f["coherence/time"].size)
    wrong = [f"/coherence/{n} is {' × '.join(map(str, f['coherence/' + n].shape))}" for n in ("fraction", "error")
             if f[f"coherence/{n}"].shape != shape]
    return ", ".join(wrong) + f", not y × time ({shape[0]} × {shape[1]})" if wrong else ""


def branch_points(group):
    """The resolved points of a branch: k [rad/m], ω and its error [rad/s]."""
    resolved = column(group, "resolved") > 0
    return {n: column(group, n)[resolved] for n in ("k", "omega", "omega_error")}


def frequency_top(d, k_max):
    """The top of the frequency axis [rad/s]: MARGIN above the highest resolved point, cut-off and
    Ioffe–Regel frequency of both branches, else above the moduli lines at k_max; never above the
    power map's Nyquist."""
    highest = []
    for branch in BRANCHES:
        g = d[branch[0]]
        p = branch_points(g)
        highest += [v for v in p["omega"] + p["omega_error"] if np.isfinite(v)]
        highest += [v for v in (number(g, "cutoff"), number(g, "ioffe_regel")) if v is not None]
    if not highest:
        highest = [c * k_max for c in (number(d, b[2]) for b in BRANCHES) if c is not None]
    omega = column(d, "omega")
    return min(MARGIN * max(highest), omega.max()) if highest else omega.max()


def power_image(ax, fig, d, power_name, component, k, omega, top):
    """The band-averaged power (k, ω) up to `top` [rad/s] as a log-scaled image, DECADES deep."""
    power = np.asarray(d[power_name][...], dtype=float)
    shown = omega <= top * 1.01
    power = power[:, shown]
    positive = power[np.isfinite(power) & (power > 0)]
    peak = positive.max() if len(positive) else 1.0
    dk = k[1] - k[0] if len(k) > 1 else 1.0
    dw = omega[1] - omega[0] if len(omega) > 1 else 1.0
    extent = [k[0] - dk / 2, k[-1] + dk / 2, (omega[0] - dw / 2) / KHZ, (omega[shown][-1] + dw / 2) / KHZ]
    image = ax.imshow(np.clip(power.T, peak * 10.0 ** -DECADES, None), origin="lower", aspect="auto", extent=extent,
                      cmap="Greys", norm=LogNorm(peak * 10.0 ** -DECADES, peak), interpolation="nearest", zorder=0)
    fig.colorbar(image, ax=ax, label=f"power of ${component}$ [{attr(d[power_name], 'unit', 'm²/s²')}]", pad=0.02)


def fig_dispersion(inp):
    """ω(k) of both branches of `inp` (missing_dispersion(inp) == "") side by side: power map behind,
    the resolved points with their errors, the moduli lines c_L k and c_T k, the long-wavelength
    fit √(c²k² + ω₀²) dashed and the Ioffe–Regel frequency dotted."""
    d = inp.f["dispersion"]
    k, omega = column(d, "k"), column(d, "omega")
    k_max = k.max() + (k[1] - k[0] if len(k) > 1 else 0.0) / 2
    top = frequency_top(d, k_max)
    kk = np.linspace(0.0, k_max, 200)
    fig = figure(TWO_COLUMN, 3.6)
    axes = fig.subplots(1, 2, sharey=True)
    bin_m = number(d, "bin_m")
    for ax, (name, power_name, _, own, component) in zip(axes, BRANCHES):
        g = d[name]
        power_image(ax, fig, d, power_name, component, k, omega, top)
        for _, _, speed_name, letter, _ in BRANCHES:
            c = number(d, speed_name)
            if c:
                ax.plot(kk, c * kk / KHZ, "-" if letter == own else "-.", color="tab:blue" if letter == "L" else "tab:green",
                        lw=0.9, label=f"$c_{letter} k$, {c:.0f} m/s", zorder=2)
        c, c_error, w0 = number(g, "long_wavelength_speed"), number(g, "long_wavelength_speed_error"), number(g, "cutoff")
        if c:
            w0 = w0 or 0.0
            ax.plot(kk, np.sqrt((c * kk) ** 2 + w0 ** 2) / KHZ, "--", color="tab:orange", lw=1.0, zorder=3,
                    label=f"fit, {c:.0f}" + (f" ± {c_error:.0f}" if c_error else "") + " m/s"
                          + (f"\n$\\omega_0/2\\pi$ = {w0 / KHZ:.3g} kHz" if w0 else ""))
        ioffe_regel = number(g, "ioffe_regel")
        if ioffe_regel:
            ax.axhline(ioffe_regel / KHZ, ls=":", color="tab:purple", lw=1.0, zorder=3,
                       label=f"Ioffe–Regel, {ioffe_regel / KHZ:.3g} kHz")
        p = branch_points(g)
        # Past the first mode whose Q falls to π the coherent wave no longer propagates: those
        # peaks (broad, held by the branch's search window) are drawn hollow.
        q = column(g, "q")[column(g, "resolved") > 0]
        past = np.cumsum(np.isfinite(q) & (q <= np.pi)) > 0
        measured = "measured" if len(p["k"]) else "measured: none resolved"
        for sel, colour, face, label in ((~past, "tab:red", "tab:red", measured),
                                         (past, "tab:gray", "none", "past Ioffe–Regel (Q ≤ π)")):
            if label.startswith("past") and not sel.any():
                continue
            ax.errorbar(p["k"][sel], p["omega"][sel] / KHZ, yerr=p["omega_error"][sel] / KHZ, fmt="o", ms=2.5,
                        color=colour, mfc=face, lw=0.7, capsize=1.5, zorder=4, label=label)
        ax.set_xlim(0.0, k_max)
        ax.set_ylim(0.0, top / KHZ)
        # Ticks in rad/mm (the data stay in rad/m): five-digit rad/m labels run into each other.
        ax.xaxis.set_major_locator(MaxNLocator(5))
        ax.xaxis.set_major_formatter(FuncFormatter(lambda x, _: f"{x / 1e3:g}"))
        ax.set_xlabel("wavenumber k [rad/mm]")
        ax.set_title(name)
        # Under the panel, below its axis label: inside, the legend would hide points or the map.
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, LEGEND_DROP), ncol=2, columnspacing=1.0)
        if bin_m:
            top_axis = ax.secondary_xaxis("top", functions=(lambda x: x * bin_m / np.pi, lambda x: x * np.pi / bin_m))
            top_axis.set_xlabel(r"$k\,w/\pi$ [1]")
    axes[0].set_ylabel(r"frequency $\omega/2\pi$ [kHz]")
    return fig


def depth_bands(y):
    """Up to DEPTHS bands below the source (y < 0), from the shallowest to the deepest, evenly
    spread; every band when none lies below."""
    below = np.flatnonzero(y < 0)
    order = below[np.argsort(-y[below])] if len(below) else np.argsort(np.abs(y))
    pick = np.unique(np.round(np.linspace(0, len(order) - 1, min(DEPTHS, len(order)))).astype(int))
    return order[pick]


def decay_fit(depth, amplitude, length, geometry):
    """The fitted A(d) = A₀ exp(−d/ℓ) (× 1/√d for the cylindrical geometry) on `depth` [m], A₀ the
    least-squares amplitude in log of the measured points (ℓ is the file's)."""
    def shape(x):
        s = np.exp(-x / length) if np.isfinite(length) else np.ones_like(x)
        return s / np.sqrt(x) if geometry == "cylindrical" else s
    good = np.isfinite(amplitude) & (amplitude > 0) & (depth > 0)
    if not good.any():
        return None
    a0 = np.exp(np.mean(np.log(amplitude[good]) - np.log(shape(depth[good]))))
    return lambda x: a0 * shape(x)


def fig_coherence(inp):
    """The coherent fraction of `inp` (missing_coherence(inp) == "") against time at a few depths
    with its error band; below it, when /depth_decay is there, the coherent amplitude against
    depth with the fit and ℓ."""
    f = inp.f
    c = f["coherence"]
    t, y = column(c, "time"), column(c, "y")
    fraction, error = (np.asarray(c[n][...], dtype=float) for n in ("fraction", "error"))
    decay = "depth_decay/depth" in f and "depth_decay/amplitude" in f
    fig = figure(ONE_COLUMN, 4.8 if decay else 2.5)
    axes = fig.subplots(2 if decay else 1, 1, squeeze=False)[:, 0]
    ax = axes[0]
    bands = depth_bands(y)
    colours = plt.cm.viridis(np.linspace(0, 0.85, max(len(bands), 2)))
    for colour, j in zip(colours, bands):
        where = f"depth {-y[j] * MM:.3g} mm" if y[j] < 0 else f"{y[j] * MM:.3g} mm above" if y[j] > 0 else "source band"
        ax.fill_between(t * 1e6, fraction[j] - error[j], fraction[j] + error[j], color=colour, alpha=0.25, lw=0)
        ax.plot(t * 1e6, fraction[j], color=colour, lw=0.9, label=where)
    ax.set_xlabel("time [µs]")
    ax.set_ylabel("coherent fraction F [1]")
    ax.set_xlim(t.min() * 1e6, t.max() * 1e6)
    ax.set_ylim(min(-0.05, np.nanmin(fraction[bands] - error[bands], initial=0.0)),
                max(1.05, np.nanmax(fraction[bands] + error[bands], initial=1.0)))
    ax.set_title("coherent fraction" if attr(c, "kind", "ensemble") == "ensemble" else "coherence along x")
    ax.grid(alpha=0.25)
    ax.legend(loc="best")
    if decay:
        ax = axes[1]
        g = f["depth_decay"]
        depth, amplitude = column(g, "depth"), column(g, "amplitude")
        ax.semilogy(depth * MM, amplitude, "o", ms=3, color="tab:blue", label="peak of the coherent $v_y$", zorder=3)
        length, length_error = number(g, "length"), number(g, "length_error")
        length = np.inf if length is None else length
        geometry = attr(g, "geometry", "plane")
        fit = decay_fit(depth, amplitude, length, geometry)
        if fit is not None:
            dd = np.linspace(max(depth[depth > 0].min(), 1e-12), depth.max(), 100)
            shape = r"$A_0 e^{-d/\ell}$" + (r"$/\sqrt{d}$" if geometry == "cylindrical" else "")
            value = (f"ℓ = {length * MM:.3g}" + (f" ± {length_error * MM:.2g}" if length_error else "") + " mm"
                     if np.isfinite(length) else "no decay (ℓ = ∞)")
            ax.semilogy(dd * MM, fit(dd), "--", color="tab:orange", lw=1.0, label=f"fit {shape}: {value}")
        ax.set_xlim(0.0, None)
        ax.set_xlabel("depth d [mm]")
        ax.set_ylabel(f"coherent amplitude [{attr(g['amplitude'], 'unit', 'm/s')}]")
        ax.set_title("depth decay")
        ax.grid(alpha=0.25, which="both")
        ax.legend(loc="best")
    return fig
