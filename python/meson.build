# The Python package as pip installs it (pyproject.toml at the top, meson-python):
# the shim and harness sources, py.typed, and a copy of the shared library inside
# the package, where hsart/_lib.py looks first. The copy is linked from the
# objects of src/meson.build's shared library: the same compilation, no version
# suffix. Installed with the tag python-runtime, the only one the wheel takes.
if not is_variable('hsart_shared')
  error('python_package needs the shared library: do not disable the python feature')
endif
py = import('python').find_installation(pure : false)
shared_library('hsart',
  objects : hsart_shared.extract_all_objects(recursive : true),
  install : true,
  install_dir : py.get_install_dir() / 'hsart',
  install_tag : 'python-runtime')
# Every module of python/hsart (tests/python/test_package.py checks the list).
py.install_sources(
  'hsart/__init__.py', 'hsart/_args.py', 'hsart/_lib.py', 'hsart/vision.py', 'hsart/memory.py',
  'hsart/loop.py', 'hsart/dataset.py', 'hsart/metrics.py', 'hsart/eval.py', 'hsart/seqslam.py',
  'hsart/synth.py', 'hsart/retime.py', 'hsart/jobs.py', 'hsart/compare.py', 'hsart/report.py', 'hsart/flashmap.py',
  'hsart/wm.py',
  'hsart/py.typed',
  subdir : 'hsart')
