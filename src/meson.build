# The core: C99, integer only, no allocation. One module per file.
hsart_sources = files(
  'status.c',
  'div.c',
  'version.c',
  'hs_image.c',
  'hs_recip_table.c',
  'hs_quantize.c',
  'hs_describe.c',
  'hs_table565.c',
  'art.c',
  'map.c',
  'loop.c',
  'seq.c',
  'seq_slope.c',
  'seq_diag.c',
  'tracker.c',
  'tracker_ram.c',
  'tracker_map.c',
  'snapshot.c',
  'stream.c',
  'persist.c',
  'journal.c',
  'seq_away.c',
  'wm.c',
)

# Static library for firmware; shared library (same sources) for the Python shim.
hsart_static = static_library('hsart', hsart_sources,
  include_directories : hsart_inc,
  c_args : hsart_c_args + hsart_option_args,
  install : true)

if not get_option('python').disabled() and host_machine.system() != 'none'
  # Only the HSART_API functions are exported (include/hsart/api.h).
  hsart_shared = shared_library('hsart', hsart_sources,
    include_directories : hsart_inc,
    c_args : hsart_c_args + hsart_option_args + ['-DHSART_BUILDING_SHARED'],
    gnu_symbol_visibility : 'hidden',
    version : meson.project_version(),
    install : true)
endif
