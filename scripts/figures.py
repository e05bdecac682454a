#!/usr/bin/env python3
"""The paper's plots from granwave HDF5 files, as PNG, PDF and SVG (matplotlib, Agg: no display needed).

Usage: figures.py [--out DIR] [--formats png,pdf,svg] FILE.h5 [FILE.h5 ...]   (normally run by `granwave figures`)

Each file is recognised by what it holds (DESIGN §5, io/run_file.h), and each figure is drawn by
its own module beside this driver:
  packing.h5   /grains, /stats        -> Fig. 2: Z and phi against p, >= 2 packings (figures_fig2.py)
  run.h5       /probes, /events       -> Fig. 3a: sigma_yy(t) at the probes, A B A' B' marked; its inset
               + its analysis.h5         the static sigma_yy l/f with the wall rows masked, from the
                 /statics/map             analysis of the same run (figures_fig3a.py)
  analysis.h5  /statics, /elastic     -> Fig. 4a: static sigma_xx, sigma_yy, sigma_xy profiles per unit
               (or run.h5 /static)       force with the elastic references of the run's walls (figures_fig4a.py)
               /statics/fwhm          -> Fig. 4b: W against depth, fitted slopes, elastic W (figures_fig4b.py)
               /waves                 -> spectra of the probes, arrival time against distance (figures_waves.py)
               /dispersion            -> omega(k) of both branches over their power, the moduli lines c k
                                         (figures_dispersion.py)
               /coherence             -> the coherent fraction against time, the amplitude against depth
               (+ /depth_decay)          (figures_dispersion.py)
               (other layouts are searched for x + sigma_* + depth|y, width|fwhm + depth|y,
               frequency + amplitude)
Whatever a figure needs and the inputs lack is skipped, and the script says so.

Exit status: 0 done (possibly with figures skipped), 2 bad input (numpy/h5py/matplotlib
missing, missing file, not HDF5, not a granwave file). --quiet: only what was skipped is said.
"""
import argparse
import os
import sys

# The figure modules sit beside this driver; `python3 -I` (isolated) does not put its folder on the path.
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figures_common as common  # noqa: E402 (first: it exits 2 when numpy, h5py or matplotlib is missing)
from figures_common import BadInput, Input, attr, save, say, slug  # noqa: E402
from figures_dispersion import fig_coherence, fig_dispersion, missing_coherence, missing_dispersion  # noqa: E402
from figures_fig2 import fig2  # noqa: E402
from figures_fig3a import fig3a  # noqa: E402
from figures_fig4a import fig4a, generic_profiles, run_profiles, statics_profiles  # noqa: E402
from figures_fig4b import fig4b, generic_widths, statics_widths  # noqa: E402
from figures_waves import analysis_spectra, fig_waves, has_waves  # noqa: E402


def assign_tags(inputs):
    """Output-name suffixes: none when a kind occurs once, else the scene name (and a number if needed)."""
    by_kind = {}
    for inp in inputs:
        by_kind.setdefault(inp.kind, []).append(inp)
    for group in by_kind.values():
        if len(group) == 1:
            continue
        seen = {}
        for inp in group:
            base = slug(inp.scene or os.path.basename(os.path.dirname(os.path.abspath(inp.path))))
            seen[base] = seen.get(base, 0) + 1
            inp.tag = f"_{base}" if seen[base] == 1 else f"_{base}{seen[base]}"


def analysis_of(run, analyses):
    """The analysis.h5 of `run` among the inputs: the one whose root attribute `source` names that
    file, else the only single-run analysis when one run and one such analysis are given, else None."""
    for a in analyses:
        source = attr(a.f, "source")
        # As given to `granwave analyze` (relative to where it ran), or beside the analysis.h5.
        for candidate in (source, os.path.join(os.path.dirname(a.path), os.path.basename(source))):
            try:
                if source and os.path.samefile(candidate, run.path):
                    return a
            except OSError:
                pass
    single = [a for a in analyses if attr(a.f, "kind", "run") == "run"]
    return single[0] if len(single) == 1 and len(analyses) == 1 else None


def draw(inputs, out, skipped):
    """Every figure the inputs allow; returns the files written."""
    written = []
    runs = [i for i in inputs if i.kind == "run"]
    analyses = [i for i in inputs if i.kind == "analysis"]
    packings = [i for i in inputs if i.kind == "packing"]

    for inp in runs:
        fig = fig3a(inp, analysis_of(inp, analyses), skipped)
        if fig:
            save(fig, out, f"fig3a_probes{inp.tag}.png", written)

    # Fig. 4a: an analysis' profiles (with elastic curves) take the place of the raw run profiles.
    profiled = elastic = False
    for inp in analyses:
        prof = statics_profiles(inp, skipped) or generic_profiles(inp)
        if prof:
            say(f"Fig. 4a from {prof['source']}")
            save(fig4a(prof), out, f"fig4a_profiles{inp.tag}.png", written)
            profiled = True
            elastic = elastic or bool(prof["elastic"])
        else:
            skipped.append(f"Fig. 4a from {inp.path}: no /statics profiles (x, y, sigma_*) found")
    if not profiled:
        for inp in runs:
            prof = run_profiles(inp)
            if prof:
                say(f"Fig. 4a from {prof['source']}")
                save(fig4a(prof), out, f"fig4a_profiles{inp.tag}.png", written)
                profiled = True
            else:
                skipped.append(f"Fig. 4a from {inp.path}: no /static field (run incomplete?)")
    if not profiled and not runs and not analyses:
        skipped.append("Fig. 4a (static profiles): needs a run.h5 or an analysis.h5")
    elif profiled and not elastic:
        skipped.append("elastic curves in Fig. 4a: no analysis.h5 with /elastic profiles among the inputs")

    drew_width = False
    for inp in analyses:
        series = statics_widths(inp) or generic_widths(inp)
        fig = fig4b(series) if series else None
        if fig:
            save(fig, out, f"fig4b_width{inp.tag}.png", written)
            drew_width = True
    if not drew_width:
        skipped.append("Fig. 4b (W against depth): no analysis.h5 with /statics/fwhm and /statics/y")

    drew_spectra = False
    for inp in analyses:
        spectra = analysis_spectra(inp)
        if spectra or has_waves(inp):
            save(fig_waves(spectra, inp), out, f"spectra{inp.tag}.png", written)
            drew_spectra = True
    if not drew_spectra:
        skipped.append("spectra: no analysis.h5 with /waves/spectrum/{frequency, amplitude}")

    for name, missing, draw_one in (("dispersion", missing_dispersion, fig_dispersion),
                                    ("coherence", missing_coherence, fig_coherence)):
        for inp in analyses:
            why = missing(inp)
            if why:
                skipped.append(f"{name} from {inp.path}: {why}")
            else:
                save(draw_one(inp), out, f"{name}{inp.tag}.png", written)

    if packings or not written:
        fig = fig2(packings, skipped)
        if fig:
            save(fig, out, "fig2_coordination.png", written)
    return written


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("inputs", nargs="+", help="analysis.h5, run.h5, packing.h5")
    parser.add_argument("--out", default=None, help="output folder (default <folder of the first input>/figures)")
    parser.add_argument("--quiet", action="store_true", help="print only warnings and errors")
    parser.add_argument("--formats", default=",".join(common.FORMATS), help="comma-separated: png, pdf, svg (default all)")
    args = parser.parse_args(argv)
    common.QUIET = args.quiet
    formats = [x.strip().lower() for x in args.formats.split(",") if x.strip()]
    bad = [x for x in formats if x not in ("png", "pdf", "svg")]
    if bad or not formats:
        sys.stderr.write(f"figures.py: error: --formats {args.formats}: choose from png, pdf, svg\n")
        return 2
    common.FORMATS[:] = formats
    try:
        inputs = [Input(p) for p in args.inputs]
    except (BadInput, OSError) as e:
        sys.stderr.write(f"figures.py: error: {e}\n")
        return 2
    out = args.out or os.path.join(os.path.dirname(args.inputs[0]) or ".", "figures")
    os.makedirs(out, exist_ok=True)
    assign_tags(inputs)
    for inp in inputs:
        say(f"{inp.path}: {inp.kind}{' (scene ' + inp.scene + ')' if inp.scene else ''}")
    skipped = []
    try:
        written = draw(inputs, out, skipped)
    except (OSError, KeyError, ValueError, TypeError, IndexError) as e:
        # h5py's errors on a damaged or truncated file, which granwave's own check did not catch
        # (the script run by hand): one line naming the inputs, not a traceback.
        names = ", ".join(i.path for i in inputs)
        sys.stderr.write(f"figures.py: error: cannot draw from {names} (damaged or truncated file?): "
                         f"{type(e).__name__}: {e}\n")
        return 2
    for s in skipped:
        print(f"figures: skipped {s}")  # also with --quiet: a figure is missing
    if not written:
        print("figures: nothing could be drawn from these inputs")
    say(f"{len(written)} figure(s) in {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
