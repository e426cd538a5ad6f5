"""The regression gate of python -m hsart.eval: a run's summary.json against an older one.

    python -m hsart.eval A B --out new --compare old/summary.json --tolerance 0.01

A metric got worse when it fell below the old value by more than the
tolerance: R@100P and AP of every method, and the operating point's precision
and recall (frames per second and the other counts aside). Recordings or
methods present in only one of the two are not compared.
"""
import json
import pathlib
import sys

GATED = ("recall_at_100_precision", "average_precision")
GATED_OPERATING = ("precision", "recall")


def regressions(new, old, tolerance):
    """Each (recording, method, metric, old, new) where new is worse than old by more than tolerance."""
    out = []
    for name, was in old.items():
        now = new.get(name)
        if not isinstance(was, dict) or now is None:
            continue
        for method, w in was.get("methods", {}).items():
            n = now.get("methods", {}).get(method)
            if n is None:
                continue
            pairs = [(k, w.get(k), n.get(k)) for k in GATED]
            pairs += [(f"operating_point.{k}", w.get("operating_point", {}).get(k), n.get("operating_point", {}).get(k))
                      for k in GATED_OPERATING]
            out += [(name, method, k, a, b) for k, a, b in pairs
                    if a is not None and b is not None and b < a - tolerance]
    return out


def compare(summary, old_path, tolerance):
    """0 when nothing got worse than OLD by more than tolerance; 1, each regression named on stdout; 2 when
    OLD cannot be read as a summary.json."""
    try:
        old = json.loads(pathlib.Path(old_path).read_text())
    except (OSError, json.JSONDecodeError, UnicodeDecodeError) as exc:
        print(f"hsart.eval: --compare {old_path}: {exc}", file=sys.stderr)
        return 2
    if not isinstance(old, dict):
        print(f"hsart.eval: --compare {old_path}: not a summary.json (an object of recordings)", file=sys.stderr)
        return 2
    worse = regressions(summary, old, tolerance)
    common = sorted(set(summary) & set(old))
    for name, method, metric, a, b in worse:
        print(f"regression: {name} {method} {metric}: {b:.6f}, was {a:.6f} (tolerance {tolerance})")
    print(f"compared {len(common)} recording(s) with {old_path}: {len(worse)} regression(s)")
    return 1 if worse else 0
