project('hsart', 'c',
  # The version is written once, in include/hsart/version.h.
  version : run_command('python3', files('tools/version.py'), check : true).stdout().strip(),
  license : 'MIT',
  meson_version : '>= 1.0.0',
  default_options : [
    'c_std=c99',
    'warning_level=3',
    'optimization=3',
    'debug=true',
  ])

# Warnings are errors in hsart's own builds (the test command, CI), never in a
# parent project that takes hsart as a subproject: its compiler may warn where
# this one does not.
if not meson.is_subproject()
  add_project_arguments('-Werror', language : ['c', 'cpp'])
endif

cc = meson.get_compiler('c')
hsart_c_args = cc.get_supported_arguments(
  '-Wshadow', '-Wstrict-prototypes', '-Wmissing-prototypes', '-Wconversion',
  '-Wno-sign-conversion', '-Wcast-qual', '-Wdouble-promotion', '-Wfloat-equal',
  '-Wvla')
# A firmware (a bare-metal host) links with --gc-sections: a section per function and per object lets the
# linker drop each one the firmware does not call, not only whole object files (tools/footprint.py links one).
if host_machine.system() == 'none'
  hsart_c_args += cc.get_supported_arguments('-ffunction-sections', '-fdata-sections')
endif

# Compile-time options trade size for speed, or for a feature left out: a weight format, the RGB565 bin table
# (include/hsart/options.h).
hsart_option_args = []
if get_option('no_errmsg')
  hsart_option_args += '-DHSART_NO_ERRMSG'
endif
if get_option('no_recip_table')
  hsart_option_args += '-DHSART_NO_RECIP_TABLE'
endif
if get_option('no_table565')
  hsart_option_args += '-DHSART_NO_TABLE565'
endif
if get_option('no_simd')
  hsart_option_args += '-DHSART_NO_SIMD'
endif
if get_option('no_seq_diag')
  hsart_option_args += '-DHSART_NO_SEQ_DIAG'
endif
if get_option('no_avx2')
  hsart_option_args += '-DHSART_NO_AVX2'
endif
if get_option('weight_bits') != 'both'
  hsart_option_args += '-DHSART_WEIGHT_BITS=' + get_option('weight_bits')
endif

if get_option('stack_usage')
  hsart_option_args += ['-fstack-usage', '-fcallgraph-info=su']
endif

hsart_inc = include_directories('include')
subdir('include')
subdir('src')

hsart_dep = declare_dependency(
  link_with : hsart_static,
  include_directories : hsart_inc)
meson.override_dependency('hsart', hsart_dep)

opencv_dep = dependency('opencv4', required : get_option('opencv'))
if opencv_dep.found() and not meson.is_cross_build()
  subdir('tools/cli')
endif

# pip install . (pyproject.toml, meson-python): the package and its copy of the library.
if get_option('python_package')
  subdir('python')
endif

cmocka_dep = dependency('cmocka', required : get_option('tests'))
if cmocka_dep.found()
  subdir('tests')
endif


summary({
  'tests' : cmocka_dep.found(),
  'opencv' : opencv_dep.found(),
  'no_errmsg' : get_option('no_errmsg'),
  'no_recip_table' : get_option('no_recip_table'),
  'no_table565' : get_option('no_table565'),
  'no_simd' : get_option('no_simd'),
  'no_seq_diag' : get_option('no_seq_diag'),
  'no_avx2' : get_option('no_avx2'),
  'weight_bits' : get_option('weight_bits'),
  'python_package' : get_option('python_package'),
}, section : 'hsart')
