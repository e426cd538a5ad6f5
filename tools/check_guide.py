#!/usr/bin/env python3
"""Run a guide's command blocks exactly as written, so that the guide cannot drift from what works.

    python3 tools/check_guide.py docs/firmware.md

Every ```sh block that follows a line `<!-- guide-test -->` runs in order,
each in a fresh `bash -euo pipefail` from the top of a scratch copy of the
repository (a temporary folder whose entries link to the repository's,
build/ and .venv/ included, with examples/ copied, so builds never touch the
working tree). HSART_DATASETS is set to the repository's
../shared/datasets when it is not set, as a guide's reader beside the
repository would find it. Exit 1, with the block and its output, at the first
block that fails.
"""
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
BLOCK = re.compile(r"<!-- guide-test -->\s*\n```sh\n(.*?)\n```", re.S)


def scratch_copy(into):
    """Links to every top-level entry of the repository but examples/, which is copied (builds go there)."""
    for entry in ROOT.iterdir():
        if entry.name in (".git", "examples", "out") or (entry.name.startswith("build") and entry.name != "build"):
            continue
        (into / entry.name).symlink_to(entry)
    shutil.copytree(ROOT / "examples", into / "examples", symlinks=True,
                    ignore=shutil.ignore_patterns("build", "*.elf"))


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    guide = pathlib.Path(sys.argv[1])
    blocks = BLOCK.findall(guide.read_text())
    if not blocks:
        sys.exit(f"{guide}: no <!-- guide-test --> block")
    with tempfile.TemporaryDirectory(prefix="hsart-guide-") as tmp:
        root = pathlib.Path(tmp)
        scratch_copy(root)
        env = dict(os.environ)
        if "HSART_DATASETS" not in env and (ROOT.parent / "shared" / "datasets").is_dir():
            env["HSART_DATASETS"] = str(ROOT.parent / "shared" / "datasets")
        for i, block in enumerate(blocks, 1):
            print(f"== {guide} block {i} of {len(blocks)}:\n{block}", flush=True)
            p = subprocess.run(["bash", "-euo", "pipefail", "-c", block], cwd=root, env=env, capture_output=True,
                               text=True)
            tail = "\n".join((p.stdout + p.stderr).splitlines()[-6:])
            print(tail)
            if p.returncode != 0:
                print(f"FAILED: block {i} of {guide} exited {p.returncode}\n{p.stdout}{p.stderr}")
                return 1
    print(f"{guide}: {len(blocks)} blocks ran as written")
    return 0


if __name__ == "__main__":
    sys.exit(main())
