"""The regression gate of python -m hsart.eval: a run's summary.json against an older one.

    python -m hsart.eval A B --out new --compare old/summary.json --tolerance 0.01

A metric got worse when it fell below the old value by more than the
tolerance: R@100P and AP of every method, and the operating point's precision
and recall (frames per second and the other counts aside). Recordings or
methods present in only one of the two are not compared; a gate that finds
no metric in both, or an old summary not shaped like one, exits 2.
"""
import json
import pathlib
import sys

GATED = ("recall_at_100_precision", "average_precision")
GATED_OPERATING = ("precision", "recall")


class SummaryError(ValueError):
    """An old summary.json that is not shaped like one: the entry at fault is named."""


def _number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _object(value, where):
    """value when it is a JSON object; SummaryError naming where otherwise."""
    if not isinstance(value, dict):
        raise SummaryError(f"{where}: not an object")
    return value


def _gated_values(entry, where):
    """{metric: value} of one method's entry, each a number or absent; SummaryError naming where otherwise."""
    operating = _object(_object(entry, where).get("operating_point", {}), f"{where}.operating_point")
    values = {k: entry.get(k) for k in GATED}
    values.update({f"operating_point.{k}": operating.get(k) for k in GATED_OPERATING})
    for k, v in values.items():
        if v is not None and not _number(v):
            raise SummaryError(f"{where}.{k}: not a number ({json.dumps(v)[:40]})")
    return values


def regressions(new, old, tolerance):
    """(compared, worse): how many metrics were in both summaries, and each (recording, method, metric, old,
    new) where new is worse than old by more than tolerance. SummaryError when old is not shaped like a
    summary.json."""
    out, compared = [], 0
    for name, was in old.items():
        methods = _object(_object(was, name).get("methods", {}), f"{name}.methods")
        now = new.get(name)
        if now is None:
            continue
        for method, w in methods.items():
            a_values = _gated_values(w, f"{name}.methods.{method}")
            n = now.get("methods", {}).get(method)
            if n is None:
                continue
            b_values = _gated_values(n, f"{name}.methods.{method}")
            for k, a in a_values.items():
                b = b_values[k]
                if a is not None and b is not None:
                    compared += 1
                    if b < a - tolerance:
                        out.append((name, method, k, a, b))
    return compared, out


def compare(summary, old_path, tolerance):
    """0 when nothing got worse than OLD by more than tolerance; 1, each regression named on stdout; 2 when
    OLD cannot be read as a summary.json, or shares no metric of a recording and method with this run (a
    gate that compared nothing has passed nothing)."""
    try:
        old = json.loads(pathlib.Path(old_path).read_text())
    except (OSError, json.JSONDecodeError, UnicodeDecodeError) as exc:
        print(f"hsart.eval: --compare {old_path}: {exc}", file=sys.stderr)
        return 2
    if not isinstance(old, dict):
        print(f"hsart.eval: --compare {old_path}: not a summary.json (an object of recordings)", file=sys.stderr)
        return 2
    try:
        compared, worse = regressions(summary, old, tolerance)
    except SummaryError as exc:
        print(f"hsart.eval: --compare {old_path}: not a summary.json: {exc}", file=sys.stderr)
        return 2
    common = sorted(set(summary) & set(old))
    if compared == 0:
        print(f"hsart.eval: --compare {old_path}: no metric of a recording and method of this run to compare "
              f"(its recordings: {', '.join(sorted(old)) or 'none'})", file=sys.stderr)
        return 2
    for name, method, metric, a, b in worse:
        print(f"regression: {name} {method} {metric}: {b:.6f}, was {a:.6f} (tolerance {tolerance})")
    print(f"compared {len(common)} recording(s) with {old_path}: {len(worse)} regression(s)")
    return 1 if worse else 0
