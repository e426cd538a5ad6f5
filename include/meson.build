install_headers(
  'hsart/hsart.h', 'hsart/options.h', 'hsart/status.h', 'hsart/version.h',
  'hsart/api.h', 'hsart/hs.h', 'hsart/art.h', 'hsart/loop.h', 'hsart/seq.h', 'hsart/tracker.h', 'hsart/map.h', 'hsart/snapshot.h', 'hsart/persist.h', 'hsart/stream.h', 'hsart/journal.h', 'hsart/wm.h',
  subdir : 'hsart')
