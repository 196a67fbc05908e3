"""What the interop checkers share: walking the files a build lists in its
manifest.json, and tallying results into one exit code.

A checker yields (label, problems) pairs; an empty problem list passes.
With --expect-failure (a deliberately broken fixture) the run succeeds only
when something fails, so that a check that cannot fail is caught.
"""

import json
import os


def manifest(root):
    """The build's manifest.json, parsed."""
    with open(os.path.join(root, "manifest.json")) as f:
        return json.load(f)


def part_files(root, formats=None, skip_kinds=()):
    """(part, format, path) for every file of every part in the manifest,
    formats sorted within a part; only `formats` when given."""
    for part in manifest(root).get("parts", []):
        if part.get("kind") in skip_kinds:
            continue
        for fmt, rel in sorted(part.get("files", {}).items()):
            if formats is None or fmt in formats:
                yield part, fmt, os.path.join(root, rel)


def run(argv, doc, check_root, name, unit):
    """Run `check_root(root)` (an iterable of (label, problems)) over every
    output directory in `argv`, print each result and the tally, and return
    the exit code: 2 without directories; 1 when a check fails, or with
    --expect-failure when none does; else 0."""
    expect_failure = "--expect-failure" in argv
    roots = [a for a in argv if a != "--expect-failure"]
    if not roots:
        print(doc)
        return 2
    passed = failed = 0
    for root in roots:
        for label, problems in check_root(root):
            if problems:
                failed += 1
                print("FAIL %s" % label)
                for p in problems:
                    print("     %s" % p)
            else:
                passed += 1
                print("ok   %s" % label)
    if expect_failure:
        # Worded so that no runner mistakes it for a failing test count.
        if failed:
            print("broken fixture rejected as it must be (%d of %d %s flagged)" % (failed, passed + failed, unit))
            return 0
        print("ERROR: the broken fixture passed every %s check: the check cannot fail" % name)
        return 1
    print("%s: %d passed, %d failed" % (name, passed, failed))
    return 1 if failed else 0
