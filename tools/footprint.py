#!/usr/bin/env python3
"""Footprint of the core on each firmware target, and the proofs that go with it.

    python tools/footprint.py [--check] [--builddir build/footprint] [TARGET...]

For each cross file of tools/cross (Cortex-M0+, M3, M4F, rv32imc) it builds
the static library at -Os with the host's warnings (-Werror), twice: with the
default options and with every size option on (-Dno_errmsg=true
-Dno_recip_table=true -Dno_seq_diag=true -Dno_table565=true -Dweight_bits=16:
the same results at 16-bit weights without an RGB565 bin table, 8-bit weights
and bin tables refused). It prints, per target:
- .text, .data and .bss of the library (Berkeley `size`, read-only data
  counted in .text, as it lives in flash), and the .text of the core without
  the storage modules (persist.c, journal.c), which a firmware that does not
  keep its memory leaves out at link time;
- what a firmware that runs the tracker links of the library: tools/footprint_firmware.c
  linked against it with --gc-sections, the .text and .rodata of libhsart.a's members
  summed from the link map, against the Cortex-M0+ goals (10 KiB by default, 8 KiB
  with the size options);
- the worst-case stack of the entry points, from GCC's call graphs
  (-fcallgraph-info=su): the deepest path of static frames. Indirect calls in
  the blob codec go to its own four stream functions, the sequence matcher's
  to a working memory's scoring; indirect calls to the caller's flash
  callbacks are not counted (add your callbacks' stack);
- RAM per view cell: 4 bytes per descriptor element of weights plus the
  16-byte hsart_cell_t (and 16 bytes of hsart_loop_cell_t with loop detection);
- the library's undefined symbols.

--check fails (exit 1) when a target breaks a proof: an undefined symbol
beyond memcpy, memset and the compiler's integer helpers (any floating-point
helper, allocator or stdio symbol fails), any .data or .bss, a 64-bit division helper
reachable from a per-frame entry point (in GCC's call graph), or a worst-case
stack above 512 bytes for a per-frame entry point, above 1024 bytes for a
storage one (saves and loads run between frames; a one-call journal save
holds its hsart_journal_saver_t, with a buffer of one program unit, on the
stack; the stepped save keeps it in the caller's memory), or a link map it cannot read. The
Cortex-M0+ goals are reported, not enforced: they are size goals, not correctness properties.
"""
import argparse
import ast
import json
import pathlib
import re
import shlex
import shutil
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
TARGETS = {  # name: (cross file, binutils prefix)
    "cortex-m0plus": ("arm-cortex-m0plus.txt", "arm-none-eabi-"),
    "cortex-m3": ("arm-cortex-m3.txt", "arm-none-eabi-"),
    "cortex-m4f": ("arm-cortex-m4f.txt", "arm-none-eabi-"),
    "rv32imc": ("riscv32-rv32imc.txt", "riscv64-unknown-elf-"),
}
VARIANTS = {"default": [],
            "minimal": ["-Dno_errmsg=true", "-Dno_recip_table=true", "-Dno_seq_diag=true", "-Dno_table565=true", "-Dweight_bits=16"]}
PER_FRAME = ["hsart_describe", "hsart_hs_quantize", "hsart_art_present", "hsart_art_present_scores",
             "hsart_loop_update", "hsart_seq_update", "hsart_tracker_frame", "hsart_wm_frame"]
STORAGE = ["hsart_persist_save", "hsart_persist_load", "hsart_persist_write", "hsart_persist_read",
           "hsart_snapshot_save", "hsart_snapshot_load", "hsart_snapshot_write", "hsart_snapshot_read",
           "hsart_journal_save", "hsart_journal_load", "hsart_journal_save_tracker", "hsart_journal_load_tracker",
           "hsart_journal_step", "hsart_art_init_map", "hsart_tracker_init_map"]
ENTRY_POINTS = PER_FRAME + STORAGE
STACK_LIMIT = 512          # per-frame entry points
STORAGE_STACK_LIMIT = 1024  # saves and loads
TEXT_GOAL_M0 = {"default": 10 * 1024, "minimal": 8 * 1024}  # the tracker as a firmware links it, per variant
DIM = 128

ALLOWED_UNDEFINED = re.compile(
    r"^(memcpy|memset|__aeabi_memcpy[48]?|__aeabi_memset[48]?|__aeabi_memclr[48]?"
    r"|__aeabi_u?idiv(mod)?|__aeabi_u?ldivmod|__aeabi_lmul|__aeabi_ll[sr][lr]|__aeabi_lasr"
    r"|__gnu_thumb1_case_[a-z]+|__(u?div|u?mod|mul|ashl|ashr|lshr)[sd]i3)$")
# libgcc's 64-bit division: hundreds of cycles on Cortex-M0+, and never reached from a per-frame function.
DIV64_HELPER = re.compile(r"^(__aeabi_u?ldivmod|__u?divdi3|__u?moddi3)$")
FLOAT_HELPER = re.compile(r"^(__aeabi_[fd]|__aeabi_[iu]?[fd]2|__.*[sdt]f[0-9]?$|__.*[sdt]f2$|__fix|__float)")
# The streams the codecs call through pointers (stream.c): the base ones, and
# the offset streams that wrap one of them (a blob inside a blob or a slot).
BASE_STREAMS = ("hsart_memory_sink", "hsart_memory_source", "window_sink", "flash_source")
WRAPPER_STREAMS = ("hsart_offset_sink", "hsart_offset_source")
SEQ_SCORERS = ("hsart_seq_scores_away",)  # what hsart_seq_t.score_candidates points to (wm.c sets it)


def build(target, variant, builddir):
    cross, _ = TARGETS[target]
    out = builddir / f"{target}-{variant}"
    options = ["-Dtests=disabled", "-Dpython=disabled", "-Dopencv=disabled", "-Doptimization=s", "-Ddebug=false",
               "-Dstack_usage=true", *VARIANTS[variant]]
    if (out / "build.ninja").exists():
        # A directory of an earlier run takes the variant's options as they are now, meson_options.txt read
        # again: `meson configure` alone refuses an option added since that run.
        subprocess.run(["meson", "setup", "--reconfigure", str(out), *options], cwd=ROOT, check=True,
                       stdout=subprocess.DEVNULL)
    else:
        subprocess.run(["meson", "setup", str(out), "--cross-file", str(ROOT / "tools" / "cross" / cross), *options],
                       cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
    subprocess.run(["ninja", "-C", str(out)], check=True, stdout=subprocess.DEVNULL)
    return out


# Outside the per-frame core: the storage modules, the taught map's loaders (map.c, tracker_map.c), the RAM queries
# (tracker_ram.c), which a firmware that sizes its arena with HSART_TRACKER_ARENA_WORDS does not link, the
# working memory (wm.c, and its matcher's scoring in seq_away.c), which only a firmware that calls hsart_wm_* links,
# and the RGB565 table's filling (hs_table565.c), which a firmware with its table in flash does not call.
STORAGE_OBJECTS = ("persist.c.o", "journal.c.o", "snapshot.c.o", "stream.c.o", "map.c.o", "tracker_map.c.o",
                   "tracker_ram.c.o", "wm.c.o", "seq_away.c.o", "hs_table565.c.o")


def sizes(prefix, lib):
    """.text, .data, .bss of the whole library, and .text without the storage modules."""
    lines = subprocess.run([prefix + "size", str(lib)], check=True, capture_output=True, text=True).stdout
    text = data = bss = core_text = 0
    for line in lines.splitlines()[1:]:
        f = line.split()
        text, data, bss = text + int(f[0]), data + int(f[1]), bss + int(f[2])
        if not f[5].startswith(STORAGE_OBJECTS):
            core_text += int(f[0])
    return text, data, bss, core_text


def cross_link_args(target):
    """The cross file's c_link_args (a list on one line): what Meson's own sanity check links a program with."""
    cross = ROOT / "tools" / "cross" / TARGETS[target][0]
    found = re.search(r"^c_link_args\s*=\s*(\[.*\])\s*$", cross.read_text(), re.M)
    if found is None:
        raise RuntimeError(f"{cross} has no one-line c_link_args = [...]")
    return ast.literal_eval(found.group(1))


def compile_args(out):
    """The flags the build compiled the library's sources with (compile_commands.json): -Os, the core's
    -m options, the variant's defines, one section a function; without the source, output and depfile."""
    entry = next(e for e in json.loads((out / "compile_commands.json").read_text())
                 if e["file"].endswith("src/art.c"))
    words, args, skip = shlex.split(entry["command"])[1:], [], False
    for w in words:
        if skip:
            skip = False
        elif w in ("-o", "-c", "-MQ", "-MF"):
            skip = True
        elif w != "-MD" and not w.startswith(("-fstack-usage", "-fcallgraph-info")):
            args.append(w)
    return args


def linked(target, out):
    """Bytes of libhsart.a that a firmware running the tracker keeps: tools/footprint_firmware.c linked
    against it with --gc-sections, its .text and .rodata sections from the library's members summed from
    the link map (libc's memcpy and memset and the compiler's helpers not counted)."""
    _, prefix = TARGETS[target]
    out = out.resolve()  # the compiler runs in it (compile_commands.json's paths are relative to it)
    lib, obj = out / "src" / "libhsart.a", out / "footprint_firmware.o"
    elf, link_map = out / "footprint_firmware.elf", out / "footprint_firmware.map"
    for step in ([prefix + "gcc", *compile_args(out), f"-I{ROOT / 'include'}", "-c",
                  str(ROOT / "tools" / "footprint_firmware.c"), "-o", str(obj)],
                 [prefix + "gcc", str(obj), str(lib), *cross_link_args(target), "-Wl,--gc-sections",
                  f"-Wl,-Map={link_map}", "-o", str(elf)]):
        done = subprocess.run(step, cwd=out, capture_output=True, text=True)
        if done.returncode != 0:
            raise RuntimeError(f"{' '.join(step[:1] + step[-2:])} failed: {done.stderr.strip()[-500:]}")
    text = link_map.read_text()
    text = text[text.index("Linker script and memory map"):]  # past the list of discarded sections
    kept = 0
    # An input section: its name, then (on the same line, or the next when the name is long) its address, size
    # and file; the file, to the end of the line, may hold spaces.
    for m in re.finditer(r"^ \.(?:text|rodata)\S*\s+0x[0-9a-f]+\s+0x([0-9a-f]+)\s+(.+)$", text, re.M):
        if m.group(2).startswith(str(lib) + "("):
            kept += int(m.group(1), 16)
    return kept


def undefined(prefix, lib):
    out = subprocess.run([prefix + "nm", "-u", str(lib)], check=True, capture_output=True, text=True).stdout
    defined = subprocess.run([prefix + "nm", "--defined-only", str(lib)], check=True, capture_output=True,
                             text=True).stdout
    have = {line.split()[-1] for line in defined.splitlines() if len(line.split()) == 3}
    return sorted({line.split()[-1] for line in out.splitlines() if line.strip().startswith("U")} - have)


def call_graph(objdir):
    """Nodes {name: (bytes, file)} and edges {name: [callee]} of every .ci file."""
    nodes, edges = {}, {}
    for ci in objdir.glob("*.ci"):
        src = ci.name.removesuffix(".c.ci")
        for m in re.finditer(r'node: \{ title: "([^"]+)" label: "[^"]*?\\n[^"]*?\\n(\d+) bytes', ci.read_text()):
            nodes[m.group(1)] = (int(m.group(2)), src)
        for m in re.finditer(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"', ci.read_text()):
            edges.setdefault(m.group(1), []).append(m.group(2))
    return nodes, edges


def worst_stack(name, nodes, edges, seen=()):
    """Deepest static stack from name; raises on recursion."""
    if name in seen:
        raise RuntimeError(f"recursion through {name}")
    own, src = nodes.get(name, (0, None))
    deepest = 0
    for callee in edges.get(name, []):
        if callee == "__indirect_call":
            # The chunked streams (stream.c) call the stream functions; the sequence matcher (seq.c)
            # calls a working memory's scoring (hsart_seq_t.score_candidates); the journal's stream
            # functions call the user's flash callbacks (not counted).
            if src == "seq":
                targets = [n for n in nodes if n.rsplit(":", 1)[-1] in SEQ_SCORERS]
            elif src == "stream":
                short = name.rsplit(":", 1)[-1]
                streams = BASE_STREAMS if short in WRAPPER_STREAMS else BASE_STREAMS + WRAPPER_STREAMS
                targets = [n for n in nodes if n.rsplit(":", 1)[-1] in streams]
            else:
                continue
        else:
            targets = [callee]
        for t in targets:
            deepest = max(deepest, worst_stack(t, nodes, edges, seen + (name,)))
    return own + deepest


def reachable(name, nodes, edges, seen=None):
    """Every function and helper that name may call, directly or not (indirect calls: the streams)."""
    seen = set() if seen is None else seen
    for callee in edges.get(name, []):
        if callee == "__indirect_call":
            continue  # the per-frame functions make none; the storage ones call the streams and callbacks
        if callee not in seen:
            seen.add(callee)
            reachable(callee, nodes, edges, seen)
    return seen


def report(target, variant, builddir):
    _, prefix = TARGETS[target]
    out = build(target, variant, builddir)
    lib = out / "src" / "libhsart.a"
    text, data, bss, core_text = sizes(prefix, lib)
    symbols = undefined(prefix, lib)
    nodes, edges = call_graph(out / "src" / "libhsart.a.p")
    stacks = {e: worst_stack(e, nodes, edges) for e in ENTRY_POINTS}
    problems = []
    bad = [s for s in symbols if not ALLOWED_UNDEFINED.match(s)]
    floats = [s for s in symbols if FLOAT_HELPER.match(s)]
    if bad:
        problems.append(f"undefined symbols beyond memcpy/memset and integer helpers: {bad}")
    if floats:
        problems.append(f"floating-point helpers: {floats}")
    if data or bss:
        problems.append(f"writable global state: .data {data} B, .bss {bss} B")
    div64 = {e: sorted(h for h in reachable(e, nodes, edges) if DIV64_HELPER.match(h.rsplit(":", 1)[-1]))
             for e in PER_FRAME}
    div64 = {e: h for e, h in div64.items() if h}
    if div64:
        problems.append(f"64-bit division reached from per-frame functions: {div64}")
    over = {e: s for e, s in stacks.items() if s > (STACK_LIMIT if e in PER_FRAME else STORAGE_STACK_LIMIT)}
    if over:
        problems.append(f"stack above {STACK_LIMIT} B per frame or {STORAGE_STACK_LIMIT} B for storage: {over}")
    try:
        firmware = linked(target, out)
    except RuntimeError as exc:
        firmware = 0
        problems.append(f"the firmware's link: {exc}")
    else:
        if not 0 < firmware <= text:
            problems.append(f"the firmware's link kept {firmware} B of the library's {text} B: its map was not read")
    print(f"{target:14s} {variant:8s} .text {text:6d} B (vision, memory, loop: {core_text:5d} B; storage, RAM queries "
          f"{text - core_text:4d} B; linked by a firmware running the tracker: {firmware:5d} B)  "
          f".data {data} B  .bss {bss} B   "
          f"stack: " + ", ".join(f"{e.removeprefix('hsart_')} {s}" for e, s in stacks.items()))
    print(f"{'':24s}undefined: {' '.join(symbols)}")
    print(f"{'':24s}64-bit division reached from describe, present, loop, seq, tracker_frame or wm_frame: "
          f"{div64 or 'none'}")
    return text, core_text, problems, {"stacks": stacks, "data": data, "bss": bss, "linked": firmware}


def markdown(rows):
    """The table of docs/performance.md: .text per target and variant, and the stacks that matter."""
    print("| target | tracker as linked, default / minimal | core .text, default / minimal | storage and RAM queries "
          "| .data / .bss | stack: tracker_frame, seq_update, snapshot_load, journal_save |")
    print("|---|---|---|---|---|---|")
    for target, by_variant in rows.items():
        (text, core, m), (_, core_min, m_min) = by_variant["default"], by_variant["minimal"]
        stacks = m["stacks"]
        print(f"| {target} | {m['linked']:,} / {m_min['linked']:,} B | {core:,} / {core_min:,} B | {text - core:,} B "
              f"| {m['data']} / {m['bss']} B | "
              + ", ".join(f"{stacks[e]} B" for e in ("hsart_tracker_frame", "hsart_seq_update",
                                                     "hsart_snapshot_load", "hsart_journal_save")) + " |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("targets", nargs="*", help=f"some of {', '.join(TARGETS)} (default: all)")
    ap.add_argument("--builddir", type=pathlib.Path, default=ROOT / "build" / "footprint")
    ap.add_argument("--check", action="store_true", help="exit 1 when a proof fails")
    ap.add_argument("--markdown", action="store_true", help="also print the table of docs/performance.md")
    args = ap.parse_args()
    targets = args.targets or list(TARGETS)
    unknown = [t for t in targets if t not in TARGETS]
    if unknown:
        ap.error(f"unknown targets {unknown}; known: {', '.join(TARGETS)}")
    missing = sorted({TARGETS[t][1] + "gcc" for t in targets if shutil.which(TARGETS[t][1] + "gcc") is None})
    if missing:
        print(f"SKIP: {', '.join(missing)} not installed (tools/bootstrap.sh installs them)")
        return 77
    failures, rows = [], {}
    print(f"RAM per view cell (dim {DIM}): weights {4 * DIM} B + hsart_cell_t 16 B = {4 * DIM + 16} B; "
          f"+ hsart_loop_cell_t 16 B with loop detection = {4 * DIM + 32} B")
    for target in targets:
        for variant in VARIANTS:
            text, core_text, problems, measured = report(target, variant, args.builddir)
            rows.setdefault(target, {})[variant] = (text, core_text, measured)
            if target == "cortex-m0plus":
                goal = TEXT_GOAL_M0[variant]
                print(f"{'':24s}Cortex-M0+ goal {goal} B: the tracker as linked "
                      f"{'within' if measured['linked'] <= goal else 'ABOVE'}")
            failures += [f"{target} {variant}: {p}" for p in problems]
    for f in failures:
        print("FAIL:", f)
    if args.markdown and set(VARIANTS) == {"default", "minimal"}:
        markdown(rows)
    print(f"footprint: {len(targets)} targets, {len(failures)} proof failures")
    return 1 if failures and args.check else 0


if __name__ == "__main__":
    sys.exit(main())
