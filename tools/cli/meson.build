# The hsart command-line tool (C), reading images and video through Debian's
# OpenCV behind a small C++ adapter (cv_adapter.cpp).
add_languages('cpp', native : false, required : true)
hsart_cli = executable('hsart',
  'cli_main.c', 'cli_options.c', 'dataset_meta.c', 'cv_adapter.cpp',
  include_directories : hsart_inc,
  link_with : hsart_static,
  dependencies : [opencv_dep, cc.find_library('m', required : false)],
  c_args : hsart_c_args,
  override_options : ['cpp_std=c++17'],
  install : true)
