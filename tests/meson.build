# One cmocka program per source file, plus an outside client that sees only
# the public headers. Each program also runs against the variant library
# built with every compile-time option on (include/hsart/options.h). On x86
# the programs whose code AVX2 changes (the memory's min-sum, in the ones
# that present descriptors to the memory; the HS binning and counting; the
# sequence matcher's candidate scores) also
# run against a library with SSE2 but not AVX2, so that each of their loops
# (portable, SSE2, AVX2) is tested on an AVX2 machine.
python3 = find_program('python3')
variant_args = ['-DHSART_NO_ERRMSG', '-DHSART_NO_RECIP_TABLE', '-DHSART_NO_TABLE565', '-DHSART_NO_SIMD', '-DHSART_NO_SEQ_DIAG']
hsart_variant = static_library('hsart_variant', hsart_sources,
  include_directories : hsart_inc,
  c_args : hsart_c_args + variant_args)
test_variants = [['', hsart_static, []], ['_options', hsart_variant, variant_args]]
if host_machine.cpu_family() in ['x86', 'x86_64']
  hsart_sse2 = static_library('hsart_sse2', hsart_sources,
    include_directories : hsart_inc,
    c_args : hsart_c_args + ['-DHSART_NO_AVX2'])
endif
sse2_tests = ['hs_quantize', 'hs_describe', 'art', 'art8', 'map', 'loop', 'seq', 'tracker']

# name: arguments (test data the program reads).
v1_blob = meson.current_source_dir() / 'data' / 'memory_v1.bin'
unit_tests = {'status' : [], 'hs_image' : [], 'hs_quantize' : [], 'hs_describe' : [], 'art' : [], 'art8' : [],
              'loop' : [], 'seq' : [], 'tracker' : [], 'snapshot' : [v1_blob], 'persist' : [v1_blob], 'journal' : [],
              'journal_tracker' : [], 'map' : [], 'tracker_map' : [], 'wm' : [], 'div' : []}
# One weight format (HSART_WEIGHT_BITS, options.h): the 8-bit suite runs against the 8-bit library too, every
# other suite against the 16-bit one, each compiled with the library's HSART_WEIGHT_BITS (weight_formats.h).
hsart_w16 = static_library('hsart_w16', hsart_sources,
  include_directories : hsart_inc,
  c_args : hsart_c_args + ['-DHSART_WEIGHT_BITS=16'])
hsart_w8 = static_library('hsart_w8', hsart_sources,
  include_directories : hsart_inc,
  c_args : hsart_c_args + ['-DHSART_WEIGHT_BITS=8'])
foreach name, test_args : unit_tests
  variants = test_variants
  if name in sse2_tests and is_variable('hsart_sse2')
    variants += [['_sse2', hsart_sse2, ['-DHSART_NO_AVX2']]]
  endif
  if name == 'art8'
    variants += [['_w8', hsart_w8, ['-DHSART_WEIGHT_BITS=8']]]
  else
    variants += [['_w16', hsart_w16, ['-DHSART_WEIGHT_BITS=16']]]
  endif
  foreach variant : variants
    exe = executable('test_' + name + variant[0], 'test_' + name + '.c',
      include_directories : hsart_inc,
      c_args : variant[2],
      link_with : variant[1],
      dependencies : cmocka_dep)
    test(name + variant[0], exe, args : test_args, suite : 'unit', timeout : 300)
  endforeach
endforeach

# A one-format library gives the full library's results for its format, and refuses the other at every door:
# tests/weight_bits.c's digests, built against each.
weight_bits_full = executable('weight_bits_full', 'weight_bits.c',
  include_directories : hsart_inc, link_with : hsart_static)
foreach bits, lib : {'16' : hsart_w16, '8' : hsart_w8}
  one_format = executable('weight_bits_' + bits, 'weight_bits.c',
    include_directories : hsart_inc, c_args : ['-DHSART_WEIGHT_BITS=' + bits], link_with : lib)
  if meson.is_cross_build()
    # Python cannot start a program of the other target: the refusals and the run, without the comparison.
    test('weight_bits_' + bits, one_format, suite : 'unit')
  else
    test('weight_bits_' + bits, python3,
      args : [meson.current_source_dir() / 'same_digests.py', weight_bits_full, one_format, bits], suite : 'unit')
  endif
endforeach

# Two instances in two threads give what they give one after the other.
threads_dep = dependency('threads')
test_threads = executable('test_threads', 'test_threads.c',
  include_directories : hsart_inc,
  link_with : hsart_static,
  dependencies : [cmocka_dep, threads_dep])
test('threads', test_threads, suite : 'unit', timeout : 300)

# The outside client is compiled against an install-like include path only.
outside = executable('test_outside_client', 'test_outside_client.c',
  include_directories : hsart_inc,
  link_with : hsart_static)
test('outside_client', outside, suite : 'client')

# The core must build without any floating-point or vector register
# (x86-64 -mgeneral-regs-only): a float anywhere is a compile error.
if host_machine.cpu_family() == 'x86_64' and cc.has_argument('-mgeneral-regs-only')
  hsart_no_fp = static_library('hsart_general_regs', hsart_sources,
    include_directories : hsart_inc,
    c_args : hsart_c_args + ['-mgeneral-regs-only'])
  outside_no_fp = executable('test_outside_client_general_regs', 'test_outside_client.c',
    include_directories : hsart_inc,
    link_with : hsart_no_fp)
  test('outside_client_general_regs', outside_no_fp, suite : 'client')
endif

# The reciprocal table and the sequence codelet in src/ are what the committed generators write.
test('seq_codelet_current', python3,
  args : [meson.project_source_root() / 'tools' / 'gen' / 'gen_seq_codelet.py', '--check'],
  suite : 'generated')
test('recip_table_current', python3,
  args : [meson.project_source_root() / 'tools' / 'gen' / 'gen_recip_table.py', '--check'],
  suite : 'generated')

# Every public header is installed and in hsart.h.
test('installed_headers', python3,
  args : [meson.current_source_dir() / 'check_installed_headers.py', meson.project_source_root() / 'include'],
  suite : 'static')

# The core calls no allocator and includes no stdio.
test('core_no_malloc', python3,
  args : [meson.current_source_dir() / 'check_core_sources.py', meson.project_source_root() / 'src'],
  suite : 'static')

# Public structs have one layout whatever the enum setting: a probe built
# with and without -fshort-enums prints the same sizes and offsets.
if cc.has_argument('-fshort-enums') and not meson.is_cross_build()
  layout_probes = []
  foreach args : [[], ['-fshort-enums']]
    layout_probes += executable('layout_probe' + (args.length() > 0 ? '_short_enums' : ''), 'layout_probe.c',
      include_directories : hsart_inc, c_args : args)
  endforeach
  test('layout_without_enum_fields', python3,
    args : [meson.current_source_dir() / 'same_output.py', layout_probes[0], layout_probes[1]], suite : 'static')
endif

# The shared library exports the public API and nothing else (include/hsart/api.h).
if is_variable('hsart_shared') and find_program('nm', required : false).found()
  test('exported_symbols', python3,
    args : [meson.current_source_dir() / 'exported_symbols.py', hsart_shared.full_path(),
            meson.project_source_root() / 'include'],
    depends : hsart_shared, suite : 'static')
endif

# Fuzz targets (tests/fuzz) replayed over their committed corpora and every
# crash found so far, without libFuzzer: a fixed input set that must never
# crash again. tools/fuzz.sh runs the coverage-guided search itself (clang).
fuzz_corpus = meson.current_source_dir() / 'fuzz' / 'corpus'
fuzz_crashes = meson.current_source_dir() / 'fuzz' / 'crashes'
fuzz_seed_dirs = {
  'persist_load' : [fuzz_corpus / 'persist', meson.current_source_dir() / 'data', fuzz_crashes / 'persist_load'],
  'journal_load' : [fuzz_corpus / 'journal', fuzz_crashes / 'journal_load'],
  'describe' : [fuzz_corpus / 'describe', fuzz_crashes / 'describe'],
  'dataset_meta' : [fuzz_corpus / 'dataset_meta', fuzz_crashes / 'dataset_meta'],
}
# What a target fuzzes beyond the library: hsart run's reading of dataset.json (tools/cli, plain C, no OpenCV).
fuzz_extra_sources = {'dataset_meta' : [meson.project_source_root() / 'tools' / 'cli' / 'dataset_meta.c']}
fuzz_extra_inc = include_directories('../tools/cli')
foreach target, dirs : fuzz_seed_dirs
  replay = executable('fuzz_replay_' + target, 'fuzz/replay.c', 'fuzz/fuzz_' + target + '.c',
    fuzz_extra_sources.get(target, []),
    include_directories : [hsart_inc, fuzz_extra_inc],
    link_with : hsart_static)
  test('fuzz_replay_' + target, replay, args : dirs, suite : 'fuzz')
endforeach

# Runs on other targets (skipped where the cross tools are missing, and in
# cross builds, whose executables cannot run on this machine directly).
if not meson.is_cross_build()
  cross_probe_args = [meson.current_source_dir() / 'cross_probe.py',
                      '--source-root', meson.project_source_root(), '--out', meson.current_build_dir() / 'cross']

  # The committed blob loads identically on a big-endian target (powerpc,
  # static, under qemu-user): same fields, same later results, same re-save.
  persist_probe = executable('persist_probe', 'persist_probe.c',
    include_directories : hsart_inc,
    link_with : hsart_static)
  test('persist_big_endian', python3,
    args : cross_probe_args + ['--host', persist_probe, '--cc', 'powerpc-linux-gnu-gcc', '--run', 'qemu-ppc-static',
            '--program', 'tests/persist_probe.c', '--expect-byte-order', 'big', '--', v1_blob],
    suite : 'cross', timeout : 600)

  # The example firmware on QEMU's mps2-an385 (Cortex-M3, semihosting) prints
  # the same digest of all its outputs as its host build.
  firmware_host = executable('firmware_host', meson.project_source_root() / 'examples' / 'firmware' / 'main.c',
    include_directories : hsart_inc,
    link_with : hsart_static)
  test('firmware_mps2_an385', python3,
    args : cross_probe_args + ['--host', firmware_host, '--cc', 'arm-none-eabi-gcc',
            '--run', 'qemu-system-arm -M mps2-an385 -cpu cortex-m3 -nographic -semihosting-config enable=on,target=native -kernel',
            '--program', 'examples/firmware/main.c', '--extra', 'examples/minimal/startup.c',
            '--include', 'examples/firmware',
            '--cflags', '-Os -mcpu=cortex-m3 -mthumb --specs=nano.specs --specs=rdimon.specs -Wl,--section-start=.vectors=0x0'],
    suite : 'cross', timeout : 600)

  # The benchmark firmware (examples/firmware/bench_main.c) on each Cortex-M
  # under QEMU with -icount shift=0: it reports the instructions of each
  # per-frame stage (examples/firmware/bench.py prints them as the tables of
  # docs/performance.md) and computes what its host build computes. The
  # Cortex-M0+ build (Thumb-1) runs on mps2-an385's M3: QEMU has no M0 board
  # with the RAM it needs.
  bench_host = executable('firmware_bench_host', meson.project_source_root() / 'examples' / 'firmware' / 'bench_main.c',
    include_directories : hsart_inc,
    link_with : hsart_static)
  bench_counts = []
  foreach stage : ['describe 160x120', 'describe 320x240', 'present 128 cells', 'present 256 cells',
                   'seq 1024 candidates', 'seq 4085 candidates', 'loop', 'tracker 256 cells full, history 256',
                   'describe 160x120, RGB565 table', 'RGB565 table, filled once']
    bench_counts += ['--expect-stderr', 'count ' + stage + ': [0-9]+ instructions']
  endforeach
  bench_targets = {
    'cortex_m0plus' : ['-mcpu=cortex-m0plus -mthumb -mfloat-abi=soft', 'mps2-an385 -cpu cortex-m3'],
    'cortex_m3' : ['-mcpu=cortex-m3 -mthumb -mfloat-abi=soft', 'mps2-an385 -cpu cortex-m3'],
    'cortex_m4f' : ['-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard', 'mps2-an386 -cpu cortex-m4'],
  }
  foreach name, target : bench_targets
    test('firmware_bench_' + name, python3,
      args : cross_probe_args + ['--host', bench_host, '--cc', 'arm-none-eabi-gcc', '--tag', name,
              '--run', 'qemu-system-arm -M ' + target[1] + ' -nographic -semihosting-config enable=on,target=native' +
                       ' -icount shift=0 -kernel',
              '--program', 'examples/firmware/bench_main.c', '--extra', 'examples/minimal/startup.c',
              '--cflags', '-Os ' + target[0] + ' --specs=nano.specs --specs=rdimon.specs -Wl,--section-start=.vectors=0x0',
              '--timeout', '500'] + bench_counts,
      suite : 'cross', timeout : 600)
  endforeach

  # Every firmware target builds with -Werror and proves: no float helper,
  # allocator or stdio symbol, no .data/.bss, worst-case stack <= 512 B.
  test('firmware_footprint', python3,
    args : [meson.project_source_root() / 'tools' / 'footprint.py', '--check',
            '--builddir', meson.current_build_dir() / 'footprint'],
    suite : 'cross', timeout : 900)
endif
