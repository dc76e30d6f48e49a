#!/usr/bin/env python3
"""Replace the generated regions of markdown files with the blocks of fragments files.

usage:
  splice_fragments.py --fragments FILE [--fragments FILE]... [--check] [--root DIR] DOC.md...

A fragments file is a sequence of blocks, blank lines between them:

  <!-- begin generated NAME -->
  ...markdown...
  <!-- end generated NAME -->

A markdown file holds the same markers around the region a program generates; everything between
a begin marker and its end marker is replaced by the lines of the fragment of that NAME (the
marker lines themselves stay). NAME is letters, digits, '.', '_' and '-'. Markers inside a code
fence of a markdown file are text, not markers (so a doc can show them).

Errors, each naming FILE:LINE (exit status 1): a marker line that is malformed, a begin marker
inside another block, an end marker without its begin marker or with another NAME, a block never
closed, text outside the blocks of a fragments file, a NAME given twice by the fragments, a
marker of a markdown file whose NAME no fragment has, a fragment whose NAME no markdown file has.

Without --check the markdown files that change are rewritten (atomically: a temporary and a
rename). With --check nothing is written: each markdown file that would change is printed as a
unified diff and the exit status is 1 (0 when all are as generated).
"""

import argparse
import difflib
import os
import re
import sys
import tempfile

# A line that is meant to be a marker; its NAME is then checked against NAME.
MARKER = re.compile(r"^\s*<!--\s*(?P<kind>begin|end)\s+generated\b(?P<rest>.*?)-->\s*$")
NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]*$")
FENCE = re.compile(r"^\s*(?P<fence>`{3,}|~{3,})(?P<info>.*)$")


class Problems(list):
    def add(self, shown, line, message):
        self.append(f"{shown}:{line}: {message}")


def marker_of(raw, shown, number, problems):
    """(kind, name) when the line is a marker, None when it is not one, ("bad", None) when it is a
    malformed one (the problem is recorded)."""
    match = MARKER.match(raw)
    if not match:
        if re.match(r"^\s*<!--\s*(begin|end)\s*generated", raw):
            problems.add(shown, number, f"a malformed marker {raw.strip()!r} (write "
                                        f"'<!-- begin generated NAME -->' or '<!-- end generated NAME -->')")
            return ("bad", None)
        return None
    name = match["rest"].strip()
    if not NAME.match(name):
        problems.add(shown, number, f"a {match['kind']} marker without a valid NAME: {raw.strip()!r} "
                                    f"(NAME is letters, digits, '.', '_' and '-')")
        return ("bad", None)
    return (match["kind"], name)


def regions(lines, shown, problems, skip_fences):
    """The generated regions of a file's lines: (name, begin index, end index) with lines[begin]
    and lines[end] the marker lines. With skip_fences, markers inside code fences are text.
    Also returns the indices of lines outside every region."""
    found, outside = [], []
    open_name, open_index = None, None
    fence = None
    for index, raw in enumerate(lines):
        number = index + 1
        text = raw.rstrip("\r\n")
        if skip_fences:
            match = FENCE.match(text)
            if fence is None and match:
                fence = match["fence"]
                continue
            if fence is not None:
                if match and match["fence"][0] == fence[0] and len(match["fence"]) >= len(fence) \
                        and not match["info"].strip():
                    fence = None
                continue
        marker = marker_of(text, shown, number, problems)
        if marker is None:
            if open_name is None:
                outside.append(index)
            continue
        kind, name = marker
        if kind == "bad":
            continue
        if kind == "begin":
            if open_name is not None:
                problems.add(shown, number, f"begin marker of {name!r} inside the block {open_name!r} "
                                            f"opened at line {open_index + 1} (a missing end marker?)")
                continue
            open_name, open_index = name, index
        else:
            if open_name is None:
                problems.add(shown, number, f"end marker of {name!r} without a begin marker")
            elif name != open_name:
                problems.add(shown, number, f"end marker of {name!r} closes the block {open_name!r} "
                                            f"opened at line {open_index + 1}")
                open_name = None
            else:
                found.append((name, open_index, index))
                open_name = None
    if open_name is not None:
        problems.add(shown, open_index + 1, f"the block {open_name!r} opened here is never closed")
    return found, outside


def read_lines(path):
    with open(path, encoding="utf-8", newline="") as f:
        return f.read().splitlines(keepends=True)


def shown_name(path, root):
    return os.path.relpath(path, root) if root else path


def read_fragments(paths, root, problems):
    """NAME -> (lines of the fragment, shown file, line of its begin marker)."""
    fragments = {}
    for path in paths:
        shown = shown_name(path, root)
        try:
            lines = read_lines(path)
        except OSError as error:
            problems.append(f"{shown}: cannot read the fragments: {error.strerror}")
            continue
        found, outside = regions(lines, shown, problems, skip_fences=False)
        for index in outside:
            if lines[index].strip():
                problems.add(shown, index + 1, "text outside the generated blocks of a fragments file")
                break
        for name, begin, end in found:
            if name in fragments:
                _, first_file, first_line = fragments[name]
                problems.add(shown, begin + 1, f"a second fragment {name!r} (the first is at "
                                               f"{first_file}:{first_line})")
                continue
            fragments[name] = (lines[begin + 1:end], shown, begin + 1)
    return fragments


def spliced(lines, found, fragments):
    """The lines of a markdown file with every region's content replaced by its fragment."""
    result, position = [], 0
    for name, begin, end in found:
        result.extend(lines[position:begin + 1])
        content = list(fragments[name][0])
        # A last fragment line without its newline still ends before the end marker.
        if content and not content[-1].endswith("\n"):
            content[-1] += "\n"
        result.extend(content)
        position = end
    result.extend(lines[position:])
    return result


def write_atomically(path, text):
    folder = os.path.dirname(os.path.abspath(path))
    handle, temporary = tempfile.mkstemp(prefix=".splice-", dir=folder)
    try:
        with os.fdopen(handle, "w", encoding="utf-8", newline="") as f:
            f.write(text)
        os.chmod(temporary, os.stat(path).st_mode & 0o7777)
        os.replace(temporary, path)
    except BaseException:
        if os.path.exists(temporary):
            os.remove(temporary)
        raise


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    parser.add_argument("docs", nargs="+", metavar="DOC.md")
    parser.add_argument("--fragments", action="append", required=True, metavar="FILE",
                        help="a fragments file (repeatable)")
    parser.add_argument("--check", action="store_true",
                        help="write nothing; print a diff of each file that would change, exit 1 then")
    parser.add_argument("--root", help="name files relative to this folder in messages")
    args = parser.parse_args()

    problems = Problems()
    fragments = read_fragments(args.fragments, args.root, problems)
    docs = []  # (path, shown, lines, regions)
    used = set()
    for path in args.docs:
        shown = shown_name(path, args.root)
        try:
            lines = read_lines(path)
        except OSError as error:
            problems.append(f"{shown}: cannot read: {error.strerror}")
            continue
        found, _ = regions(lines, shown, problems, skip_fences=True)
        for name, begin, _ in found:
            if name not in fragments:
                problems.add(shown, begin + 1, f"no fragment {name!r} in "
                                               f"{', '.join(shown_name(p, args.root) for p in args.fragments)}")
            used.add(name)
        docs.append((path, shown, lines, found))
    for name, (_, shown, line) in sorted(fragments.items(), key=lambda item: (item[1][1], item[1][2])):
        if name not in used:
            problems.add(shown, line, f"the fragment {name!r} has no marker in the markdown files given")
    if problems:
        print("\n".join(problems))
        print(f"{len(problems)} problems with generated blocks; nothing written")
        return 1

    differing = 0
    for path, shown, lines, found in docs:
        new = spliced(lines, found, fragments)
        if new == lines:
            continue
        differing += 1
        if args.check:
            sys.stdout.writelines(difflib.unified_diff(lines, new, f"a/{shown}", f"b/{shown}"))
        else:
            write_atomically(path, "".join(new))
            print(f"{shown}: {len(found)} generated blocks written")
    blocks = sum(len(found) for _, _, _, found in docs)
    if args.check and differing:
        print(f"{differing} of {len(docs)} files differ from the fragments")
        return 1
    if not differing:
        print(f"{len(docs)} files as generated ({blocks} generated blocks)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
