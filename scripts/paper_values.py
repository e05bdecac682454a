"""The paper's values (Gland, Wang & Makse) from scenes/paper/paper_values.json, the one copy that
granwave's C++ report builds in too. $GRANWAVE_PAPER_VALUES names another file.

    from paper_values import paper
    paper("phi_2e3")        -> 0.86     (the number as the paper writes it)
    entry("z_exponent")     -> the whole entry: quantity, text, kind, where, quote (and error)
"""
import json
import os
from fractions import Fraction

_HERE = os.path.dirname(os.path.abspath(__file__))
_DEFAULT = os.path.join(_HERE, os.pardir, "scenes", "paper", "paper_values.json")
_cache = None


def values():
    """Every entry of the file, by key."""
    global _cache
    if _cache is None:
        with open(os.environ.get("GRANWAVE_PAPER_VALUES") or _DEFAULT, encoding="utf-8") as f:
            _cache = json.load(f)["values"]
    return _cache


def entry(key):
    return values()[key]


def paper(key):
    """The number of a value as the paper writes it ("1/3" is a fraction)."""
    return float(Fraction(entry(key)["text"]))
