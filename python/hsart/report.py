"""Tables across the recordings of one python -m hsart.eval run, written beside summary.json and sweep.json.

    summary.md    one row per recording and method (markdown)
    summary.csv   the same, for spreadsheets and scripts
    sweep.md      the sweep's grid per recording and its leave-one-out table
"""
import csv

COLUMNS = ("recording", "frames", "positive_queries", "method", "recall_at_100_precision", "average_precision",
           "detections", "loops", "false_loops", "precision", "recall")
HEADERS = ("recording", "frames", "positive queries", "method", "R@100P", "AP", "detections", "loops", "false",
           "precision", "recall")


def summary_rows(summary):
    """One dict of COLUMNS per recording and method, recordings in the summary's order."""
    rows = []
    for name, m in summary.items():
        for method, r in m["methods"].items():
            op = r["operating_point"]
            rows.append({"recording": name, "frames": m["frames"], "positive_queries": m["positive_queries"],
                         "method": method, "recall_at_100_precision": r["recall_at_100_precision"],
                         "average_precision": r["average_precision"], "detections": r["detections"],
                         "loops": op["loops"], "false_loops": op["false_loops"], "precision": op["precision"],
                         "recall": op["recall"]})
    return rows


def _cell(value):
    return f"{value:.3f}" if isinstance(value, float) else str(value)


def markdown(headers, rows):
    lines = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
    lines += ["| " + " | ".join(_cell(v) for v in row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def write_summary_tables(out, summary):
    """out/summary.md and out/summary.csv; returns their paths."""
    rows = summary_rows(summary)
    md = out / "summary.md"
    md.write_text("# Every recording and method\n\nR@100P: recall at 100% precision; AP: average precision; "
                  "loops, false, precision and recall: at the threshold in use.\n\n"
                  + markdown(HEADERS, [[r[c] for c in COLUMNS] for r in rows]))
    path = out / "summary.csv"
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    return [md, path]


def write_sweep_table(out, report):
    """out/sweep.md from sweep()'s report; returns its path."""
    grid = [[name, g["vigilance"], g["length"], g["cell_mean_window"], g["recall_at_100_precision"],
             g["average_precision"]] for name, points in report["grid"].items() for g in points]
    transfer = [[t["left_out"], t["vigilance"], t["length"], t["cell_mean_window"], t["min_trajectory_match"],
                 t["min_recognised"], t["min_score"], t["min_follow_score"], t["min_follow_match"], t["backfill"],
                 int(t["keep_path"]), t["loops"],
                 t["false_loops"], t["recall"], t["recall_at_100_precision"], t["average_precision"],
                 t["false_loops_other_weight_bits"]] for t in report["transfer"]]
    c = report["chosen_on_all"]
    text = ("# Sweep\n\n## The grid, per recording\n\n"
            + markdown(("recording", "vigilance", "length", "cell_mean_window", "R@100P", "AP"), grid)
            + "\n## Leave one out: chosen on the others, measured on the one left out\n\n"
            + markdown(("left out", "vigilance", "length", "cell_mean_window", "min_trajectory_match", "min_recognised",
                        "min_score", "min_follow_score", "min_follow_match", "backfill",
                        "keep_path", "loops", "false", "recall", "R@100P", "AP", "false, other weight format"), transfer)
            + f"\nChosen on all: vigilance {c['vigilance']:.4g}, length {c['length']}, cell_mean_window "
              f"{c['cell_mean_window']}, min_trajectory_match {c['min_trajectory_match']}, min_recognised "
              f"{c['min_recognised']}, min_score {c['min_score']}, min_follow_score {c['min_follow_score']}, "
              f"min_follow_match {c['min_follow_match']}, backfill {c['backfill']}, keep_path "
              f"{int(c['keep_path'])} (mean recall {c['mean_recall']:.3f}, {c['mean_recall_following']:.3f} "
              f"following, {c['mean_recall_backfill']:.3f} with the backfill and keep_path; mean AP of the grid point "
              f"{c['mean_average_precision']:.3f}).\n")
    path = out / "sweep.md"
    path.write_text(text)
    return path
