"""Where the tests find ../shared/datasets (HSART_DATASETS, else beside the repository) and the hsart
command-line tool (HSART_CLI, else the build tree's)."""
import os
import pathlib

REPO = pathlib.Path(__file__).resolve().parent.parent.parent
CLI = pathlib.Path(os.environ.get("HSART_CLI", REPO / "build" / "tools" / "cli" / "hsart"))
CLI_MISSING = f"{CLI} not built (meson feature 'opencv')"


def datasets_root():
    env = os.environ.get("HSART_DATASETS")
    return pathlib.Path(env) if env else REPO.parent / "shared" / "datasets"
