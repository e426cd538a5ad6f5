"""What the measuring tools share: the recordings they run on by default (tools/recognised.py,
tools/full_memory.py, tools/weight_bits.py), and a plain or Markdown table (the first two)."""
import os
import pathlib

ROOT = pathlib.Path(__file__).resolve().parent.parent


def default_recordings():
    """The shared recordings with images/ (../shared/datasets, or $HSART_DATASETS), then the synthetic routes
    that tools/results.sh generates under out/, each group by folder name."""
    shared = pathlib.Path(os.environ.get("HSART_DATASETS", ROOT.parent / "shared" / "datasets"))
    found = sorted(d for d in shared.glob("*") if (d / "images").is_dir())
    return found + sorted(d for d in (ROOT / "out").glob("synthetic*") if (d / "dataset.json").is_file())


def print_table(head, rows, markdown):
    """The rows under their head: a Markdown table, or columns two spaces apart."""
    if markdown:
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        for row in rows:
            print("| " + " | ".join(str(x) for x in row) + " |")
    else:
        print("  ".join(head))
        for row in rows:
            print("  ".join(str(x) for x in row))
