"""Where the tests find ../shared/datasets: HSART_DATASETS, else beside the repository."""
import os
import pathlib

REPO = pathlib.Path(__file__).resolve().parent.parent.parent


def datasets_root():
    env = os.environ.get("HSART_DATASETS")
    return pathlib.Path(env) if env else REPO.parent / "shared" / "datasets"
