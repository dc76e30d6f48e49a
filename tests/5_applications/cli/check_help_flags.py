#!/usr/bin/env python3
"""check_help_flags.py RMDP CLI_MD: each command's `rmdp COMMAND --help` and its section of
docs/cli.md list the same flags, so that they cannot drift apart.

A command's section is the one headed "## `rmdp COMMAND`". Its synopsis (the first fenced block
of the section) must name every flag of --help (one name of each, e.g. `-o` for `-o,--output`)
and no flag --help lacks; its tables, with those of the "... options" sections it links to, must
name every flag by all of its names in their first column. -h/--help is documented once, for
every command. Exit status 0 when all agree, 1 with the differences otherwise."""

import re
import subprocess
import sys

COMMANDS = ["check", "compile", "abstract", "learn", "show", "run", "report", "translate"]
FLAG = r"-{1,2}[A-Za-z][A-Za-z0-9-]*"


def help_flags(rmdp, command):
    """The flags of --help as groups of names: [{"-o", "--output"}, ...]."""
    text = subprocess.run([rmdp, command, "--help"], capture_output=True, text=True,
                          check=True).stdout
    groups = []
    for line in text.splitlines():
        match = re.match(r"^  (" + FLAG + r"(?:," + FLAG + r")*)", line)
        if match:
            names = set(match.group(1).split(","))
            if names != {"-h", "--help"}:
                groups.append(names)
    return groups


def sections(markdown):
    """{anchor: (title, body)} of the '## ' sections, anchors as GitHub makes them."""
    result = {}
    parts = re.split(r"^## (.*)$", markdown, flags=re.M)
    for title, body in zip(parts[1::2], parts[2::2]):
        anchor = re.sub(r"[^\w\- ]", "", title.lower()).replace(" ", "-")
        result[anchor] = (title, body)
    return result


def table_flags(body):
    flags = set()
    for line in body.splitlines():
        if line.startswith("|"):
            first = line.split("|")[1]
            flags.update(re.findall(r"`(" + FLAG + r")", first))
    return flags


def synopsis_flags(body):
    block = re.search(r"^```[^\n]*\n(.*?)^```", body, flags=re.M | re.S)
    if not block:
        return None
    return set(re.findall(r"(?:^|(?<=[\s\[|(]))(" + FLAG + r")", block.group(1), flags=re.M))


def main():
    rmdp, doc = sys.argv[1], sys.argv[2]
    with open(doc, encoding="utf-8") as f:
        all_sections = sections(f.read())
    problems = []
    for command in COMMANDS:
        anchor = "rmdp-" + command
        if anchor not in all_sections:
            problems.append(f"{doc}: no section '## `rmdp {command}`'")
            continue
        body = all_sections[anchor][1]
        groups = help_flags(rmdp, command)
        accepted = set().union(*groups) if groups else set()
        described = table_flags(body)
        for linked in re.findall(r"\]\(#([\w-]+)\)", body):
            if linked in all_sections and "options" in all_sections[linked][0].lower():
                described |= table_flags(all_sections[linked][1])
        synopsis = synopsis_flags(body)
        where = f"{doc}, `rmdp {command}`"
        if synopsis is None:
            problems.append(f"{where}: no synopsis block")
            synopsis = set()
        for names in groups:
            shown = "/".join(sorted(names, key=len))
            if not names & synopsis:
                problems.append(f"{where}: the synopsis lacks {shown}")
            for name in sorted(names - described):
                problems.append(f"{where}: no table row names {name}")
        for name in sorted(synopsis - accepted - {"-h", "--help"}):
            problems.append(f"{where}: the synopsis names {name}, which `rmdp {command} --help` "
                            "does not list")
    for problem in problems:
        print(problem)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
