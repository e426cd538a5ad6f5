"""The committed blobs of tests/data (gen_persist_v1.py, gen_tracker_v2.py): history, never refreshed.

A generator builds its blob and a summary of it; `publish` writes both the first time, refuses to overwrite
them without --force, and with --check only compares the blob with what the library writes now.
"""
import argparse
import json


def arguments(description, what):
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--force", action="store_true", help=f"overwrite the committed {what}")
    ap.add_argument("--check", action="store_true", help=f"compare with the committed {what}, write nothing")
    return ap.parse_args()


def publish(args, out, blob, summary, detail):
    """out: the path without suffix (.bin, .json); summary: a JSON-able dict; detail: for the message."""
    bin_path, json_path = out.with_suffix(".bin"), out.with_suffix(".json")
    if args.check:
        same = bin_path.read_bytes() == blob
        print(f"{bin_path.name}: {'the library writes the same bytes' if same else 'DIFFERS from what the library writes'}")
        return 0 if same else 1
    if bin_path.exists() and not args.force:
        print(f"{bin_path} exists; it is history and must not change (use --force only for a new version)")
        return 1
    bin_path.write_bytes(blob)
    json_path.write_text(json.dumps(summary, indent=1) + "\n")
    print(f"wrote {bin_path} ({len(blob)} bytes, {detail}) and {json_path.name}")
    return 0
