"""Generated source files of src/ (gen_recip_table.py, gen_seq_codelet.py): always refreshed from their generator.

`write_or_check` writes the text, or with --check in argv compares the committed file with it, so that the
test suite can prove the file is current (exit status 1 when it is not).
"""


def write_or_check(target, text, argv):
    """target: a pathlib.Path; text: the file as the generator writes it; argv: the generator's arguments."""
    if "--check" in argv:
        if not target.exists() or target.read_text() != text:
            print(f"{target} is out of date: run its generator")
            return 1
        print(f"{target} is current")
        return 0
    target.write_text(text)
    print(f"wrote {target}")
    return 0
