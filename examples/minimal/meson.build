# A firmware that takes hsart as a Meson subproject (subprojects/hsart).
#   meson setup build --cross-file subprojects/hsart/tools/cross/arm-cortex-m3.txt --buildtype=minsize
#   ninja -C build
project('minimal-firmware', 'c', default_options : ['c_std=c99'])

hsart_dep = subproject('hsart',
  default_options : ['tests=disabled', 'python=disabled', 'opencv=disabled']).get_variable('hsart_dep')

executable('minimal.elf', 'main.c', 'startup.c',
  dependencies : hsart_dep,
  link_args : ['-Wl,--section-start=.vectors=0x0', '-Wl,--gc-sections', '-Wl,--undefined=vectors'])
