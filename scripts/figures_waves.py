"""The waves of an analysis.h5: amplitude spectra of the probes with their dominant peaks, and the
arrival times against distance with the fitted speeds (the headline: the event front's)."""
import numpy as np
import matplotlib.pyplot as plt

from figures_common import ONE_COLUMN, attr, column, figure, probe_label, scalar, walk

ARRIVALS = (("arrival_envelope", "envelope", "envelope"), ("arrival_correlation", "cross-correlation", "correlation"),
            ("arrival_front", "event front", "front"))  # dataset, label, /waves/speed/<name>


def analysis_spectra(inp):
    """Every group with a frequency axis and an amplitude (probes × frequencies)."""
    f = inp.f
    found = []
    for name, ds in walk(f).items():
        if name.rsplit("/", 1)[-1] not in ("frequency", "frequencies"):
            continue
        parent_name = name.rsplit("/", 1)[0] if "/" in name else "/"
        parent = f[parent_name]
        amp = next((parent[k] for k in ("amplitude", "amplitudes", "power", "spectrum") if k in parent), None)
        if amp is None:
            continue
        fr = np.asarray(ds[...], dtype=float).ravel()
        a = np.asarray(amp[...], dtype=float)
        a = a[None, :] if a.ndim == 1 else a
        if a.shape[-1] != len(fr):
            if a.shape[0] != len(fr):
                continue
            a = a.T
        found.append({"group": parent_name, "frequency": fr, "amplitude": a, "unit": attr(amp, "unit", "?"),
                      "name": amp.name.rsplit("/", 1)[-1], "window": attr(amp, "window")})
    return found


def short_label(pos, p):
    """The probe's depth, with its x where the probes do not share one."""
    if pos is None or p >= len(pos):
        return probe_label(pos, p)
    return f"depth {-pos[p][1]:g} l" if np.all(pos[:, 0] == pos[0, 0]) else probe_label(pos, p)


def has_waves(inp):
    return "waves/distance" in inp.f


def fig_waves(spectra, inp):
    """The figure of the spectra (analysis_spectra) and the arrivals of `inp`."""
    f = inp.f
    arrivals = [a for a in ARRIVALS if f"waves/{a[0]}" in f]
    has_arrivals = has_waves(inp) and arrivals
    panels = len(spectra) + (1 if has_arrivals else 0)
    fig = figure(ONE_COLUMN, 2.4 * panels)
    axes = fig.subplots(panels, 1, squeeze=False)
    pos = np.asarray(f["waves/probe_position"][...], dtype=float).reshape(-1, 2) if "waves/probe_position" in f else None
    dominant = np.asarray(f["waves/dominant_frequency"][...], dtype=float) if "waves/dominant_frequency" in f else None
    for ax, sp in zip(axes[: len(spectra), 0], spectra):
        colours = plt.cm.viridis(np.linspace(0, 0.85, max(sp["amplitude"].shape[0], 2)))
        positive = sp["frequency"] > 0
        for p, row in enumerate(sp["amplitude"]):
            ax.loglog(sp["frequency"][positive] * 1e-3, np.abs(row[positive]), color=colours[p], lw=0.8,
                      label=short_label(pos, p))
            if dominant is not None and p < len(dominant):
                for fd in np.atleast_1d(dominant[p]):
                    if np.isfinite(fd) and fd > 0:
                        ax.axvline(fd * 1e-3, color=colours[p], lw=0.6, ls=":")
        ax.set_xlabel("frequency [kHz]")
        ax.set_ylabel(f"{sp['name']} [{sp['unit']}]")
        ax.set_title("spectra")
        ax.grid(alpha=0.25, which="both")
        ax.legend(loc="upper left")  # low frequencies: below the spectra's peaks
    if has_arrivals:
        ax = axes[-1, 0]
        dist = column(f, "waves/distance") * 1e3
        for k, label, speed_name in arrivals:
            t = column(f, f"waves/{k}") * 1e6
            good = np.isfinite(t) & np.isfinite(dist[: len(t)])
            speed = scalar(f, f"waves/speed/{speed_name}/speed")
            err = scalar(f, f"waves/speed/{speed_name}/speed_error")
            delay = scalar(f, f"waves/speed/{speed_name}/delay")
            text_speed = f": {speed:.0f}" + (f" ± {err:.0f}" if err else "") + " m/s" if speed else ""
            line, = ax.plot(dist[: len(t)][good], t[good], "o", ms=3, label=label + text_speed)
            if speed and delay is not None:
                dd = np.array([0, dist.max()])
                ax.plot(dd, (delay + dd * 1e-3 / speed) * 1e6, "--", lw=0.9, color=line.get_color())
        ax.set_xlabel("distance from the force [mm]")
        ax.set_ylabel("arrival time [µs]")
        ax.set_xlim(0, None)
        ax.grid(alpha=0.25)
        ax.legend()
        ax.set_title("arrivals")
    return fig
