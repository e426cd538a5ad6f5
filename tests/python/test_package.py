"""The package as a caller gets it: what `import hsart` loads, where its library comes from, its version,
its type hints. The same tests run against the development shim (python/ on the path) and, in the wheel
stage of tools/test.sh, against the wheel installed in a clean virtual environment."""
import importlib
import importlib.metadata
import inspect
import os
import pathlib
import re
import subprocess
import sys

import pytest

import hsart
from data_paths import REPO

PACKAGE = pathlib.Path(hsart.__file__).resolve().parent
HARNESS = ("hsart.eval", "hsart.dataset", "hsart.metrics", "hsart.synth", "hsart.seqslam", "hsart.jobs",
           "hsart.compare", "hsart.report", "hsart.flashmap")


def run_python(code, tmp_path, **env):
    """python -c code in a folder outside the repository, with env changed (None removes a variable)."""
    environ = dict(os.environ)
    for k, v in env.items():
        if v is None:
            environ.pop(k, None)
        else:
            environ[k] = v
    return subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=environ, capture_output=True, text=True,
                          timeout=120)


def test_import_loads_numpy_and_the_library_only(tmp_path):
    p = run_python("import sys, hsart; print('\\n'.join(sorted(sys.modules)))", tmp_path)
    assert p.returncode == 0, p.stderr
    modules = set(p.stdout.split())
    assert "numpy" in modules and "hsart._lib" in modules
    loaded = sorted(m for m in modules if m in HARNESS or m.split(".")[0] in ("matplotlib", "cv2", "distributed",
                                                                             "dask", "scipy", "PIL"))
    assert not loaded, f"import hsart loads {loaded}"


def test_harness_modules_stay_importable():
    for name in HARNESS:
        assert importlib.import_module(name).__name__ == name


def test_version_is_written_once():
    """One version, HSART_VERSION_MAJOR/_MINOR/_PATCH of include/hsart/version.h: meson.build's project version
    (tools/version.py), the C library's HSART_VERSION_STRING, hsart.__version__ and, for an installed package,
    its metadata."""
    header = (REPO / "include" / "hsart" / "version.h").read_text()
    numbers = [re.search(rf"^#define HSART_VERSION_{p} (\d+)$", header, re.M) for p in ("MAJOR", "MINOR", "PATCH")]
    assert all(numbers), "version.h lost a HSART_VERSION_MAJOR/_MINOR/_PATCH line"
    version = ".".join(n.group(1) for n in numbers)
    p = subprocess.run([sys.executable, str(REPO / "tools" / "version.py")], capture_output=True, text=True)
    assert p.returncode == 0 and p.stdout.strip() == version, p.stderr
    assert "version : run_command('python3', files('tools/version.py')" in (REPO / "meson.build").read_text()
    assert hsart.library_version() == version
    assert hsart.__version__ == version
    if REPO not in PACKAGE.parents:  # installed: the wheel's metadata is meson's project version
        assert importlib.metadata.version("hsart") == version
    written = [str(f.relative_to(REPO)) for f in (REPO / "python").rglob("*.py")
               if re.search(r"""__version__\s*=\s*["']\d""", f.read_text())]
    assert not written, f"a version number written outside version.h: {written}"


def test_version_script_names_a_broken_header(tmp_path):
    sys.path.insert(0, str(REPO / "tools"))
    try:
        import version as version_script
    finally:
        sys.path.pop(0)
    broken = tmp_path / "version.h"
    broken.write_text("#define HSART_VERSION_MAJOR 1\n#define HSART_VERSION_MINOR 2\n")
    with pytest.raises(ValueError, match="HSART_VERSION_PATCH"):
        version_script.version(broken)


def test_library_is_the_packages_own_unless_overridden():
    """HSART_LIBRARY wins; else a package that carries libhsart.so loads it; an installed package (outside the
    repository) must carry one."""
    loaded = pathlib.Path(hsart.library_path()).resolve()
    if os.environ.get("HSART_LIBRARY"):
        assert loaded == pathlib.Path(os.environ["HSART_LIBRARY"]).resolve()
        return
    own = PACKAGE / "libhsart.so"
    if REPO not in PACKAGE.parents:
        assert own.exists(), f"the installed package at {PACKAGE} carries no libhsart.so"
    if own.exists():
        assert loaded == own
    else:
        assert loaded == (REPO / "build" / "src" / "libhsart.so").resolve()


def test_hsart_library_overrides_the_packaged_one(tmp_path):
    missing = tmp_path / "no" / "libhsart.so"
    p = run_python("import hsart", tmp_path, HSART_LIBRARY=str(missing))
    assert p.returncode != 0 and "LibraryNotFound" in p.stderr and str(missing) in p.stderr


def test_typed():
    """py.typed is packaged, and every public function and method of the shim has its parameters and return
    annotated."""
    assert (PACKAGE / "py.typed").exists()
    missing = []
    for name in hsart.__all__:
        obj = getattr(hsart, name)
        if not (inspect.isfunction(obj) or inspect.isclass(obj)):
            continue
        members = [(name, obj)] if inspect.isfunction(obj) else \
            [(f"{name}.{m}", f) for m, f in vars(obj).items()
             if (not m.startswith("_") or m in ("__init__", "__call__")) and inspect.isfunction(f)] + \
            [(f"{name}.{m}", f.__func__) for m, f in vars(obj).items()
             if not m.startswith("_") and isinstance(f, (classmethod, staticmethod))] + \
            [(f"{name}.{m}", f.fget) for m, f in vars(obj).items() if isinstance(f, property)]
        for label, fn in members:
            sig = inspect.signature(fn)
            for p in sig.parameters.values():
                if p.name not in ("self", "cls") and p.annotation is inspect.Parameter.empty:
                    missing.append(f"{label}({p.name})")
            if sig.return_annotation is inspect.Signature.empty:
                missing.append(f"{label} -> ?")
    assert not missing, f"not annotated: {missing}"


def test_meson_installs_every_module():
    """python/meson.build lists each file of python/hsart (a module left out would be missing from the wheel)."""
    listed = set(re.findall(r"'hsart/([^']+)'", (REPO / "python" / "meson.build").read_text()))
    present = {p.name for p in (REPO / "python" / "hsart").iterdir() if p.suffix == ".py" or p.name == "py.typed"}
    assert listed == present
