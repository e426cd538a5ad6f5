"""The README's C example compiles as it stands, with warnings as errors (it is what a reader copies)."""
import pathlib
import re
import shutil
import subprocess
import sys

import pytest

from data_paths import REPO


@pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler")
def test_readme_c_example_compiles(tmp_path):
    blocks = re.findall(r"```c\n(.*?)```", (REPO / "README.md").read_text(), re.S)
    assert blocks, "README.md has no C example"
    source = tmp_path / "readme_example.c"
    source.write_text(blocks[0])
    p = subprocess.run(["cc", "-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-I", str(REPO / "include"),
                        "-c", str(source), "-o", str(tmp_path / "readme_example.o")], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert len(blocks[0].splitlines()) <= 20  # the README's promise: a 20-line example


def test_readme_python_example_runs(tmp_path):
    """The README's Python example, as a reader runs it from the top of the repository."""
    pytest.importorskip("cv2")
    blocks = re.findall(r"```python\n(.*?)```", (REPO / "README.md").read_text(), re.S)
    assert blocks, "README.md has no Python example"
    if not (REPO.parent / "shared" / "datasets" / "rtabmap-samples").is_dir():
        pytest.skip("the example reads ../shared/datasets/rtabmap-samples")
    script = tmp_path / "readme_example.py"
    script.write_text(blocks[0] + "\nprint('frames', pipe.frame)\n")
    p = subprocess.run([sys.executable, str(script)], cwd=REPO, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert p.stdout.splitlines()[-1] == "frames 84"
