#!/usr/bin/env python3
"""Keep the documentation true: check its code fences, run its command blocks, extract its C++.

usage:
  check_docs.py fences FILE.md...
      every fence is closed, has a language, and no block swallows the next one's opening fence
  check_docs.py run FILE.md --source DIR [--path DIR]... [--timeout S] [--memory-limit KB] [--update]
      run the ```console and ```sh blocks of FILE.md in order, in a fresh temporary folder whose
      domains/, kb/ and examples/ are DIR's (symlinks), with each --path DIR first on PATH; compare
      the output of ```console commands with the one shown; --update writes the actual output of
      the commands whose output differs back into FILE.md
  check_docs.py runnable FILE.md...
      print the files that have blocks to run
  check_docs.py cpp --out DIR [--root DIR] FILE.md...
      write every ```cpp block to DIR/<file>_l<line>.cpp (with a #line directive, so that compiler
      messages name the markdown file and line) and print their paths, one a line
  check_docs.py cpp --check DIR [--root DIR] FILE.md...
      fail when the files in DIR are not those the markdown files give (a stale extraction)

The convention (docs/architecture.md, "How the docs are tested"):
  ```console      lines "$ CMD" are commands; the lines after one, up to the next "$ ", are its
                  output (stdout and stderr together); a line "..." stands for any number of lines;
                  trailing spaces and trailing empty lines are ignored; a last output line
                  "[exit N]" is the expected exit status (0 otherwise). A command line ending in
                  a backslash continues on the next line, a here-document (<<EOF) up to its
                  delimiter line.
  ```sh           every line is a command that must exit 0 (output not compared); empty lines and
                  lines starting with # are skipped; continuations and here-documents as above.
  ```console illustrative, ```sh illustrative   not run.
  ```cpp          a complete translation unit, compiled against the public headers.
  any other language is data and is not run. A fence without a language is an error.
"""

import argparse
import difflib
import os
import re
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time

FENCE = re.compile(r"^(?P<indent>\s*)(?P<fence>`{3,}|~{3,})(?P<info>.*)$")
RUN_LANGUAGES = ("console", "sh")
FLAGS = {"illustrative"}
EXIT_LINE = re.compile(r"^\[exit (\d+)\]$")
LINKED_FOLDERS = ("domains", "kb", "examples")


class Block:
    def __init__(self, path, line, indent, fence, info):
        self.path = path  # the markdown file as named in messages
        self.line = line  # 1-based line of the opening fence
        self.indent = indent
        self.fence = fence
        words = info.split()
        self.language = words[0] if words else ""
        self.flags = words[1:]
        self.lines = []  # content lines, the fence's indentation removed
        self.end = None  # 1-based line of the closing fence, None when never closed

    @property
    def illustrative(self):
        return "illustrative" in self.flags

    @property
    def runnable(self):
        return self.language in RUN_LANGUAGES and not self.illustrative


def parse(path, text, shown=None):
    """The fenced blocks of a markdown text, and the problems of its fences."""
    shown = shown or path
    blocks, problems = [], []
    current = None
    for number, raw in enumerate(text.splitlines(), start=1):
        match = FENCE.match(raw)
        if current is None:
            if match and not (match["fence"][0] == "`" and "`" in match["info"]):
                current = Block(shown, number, match["indent"], match["fence"], match["info"])
                if not current.language:
                    problems.append(f"{shown}:{number}: a fence without a language: write ```text or "
                                    f"```json for data, ```console or ```sh for commands that run, "
                                    f"```cpp for C++ that compiles")
                elif current.language in RUN_LANGUAGES or current.language == "cpp":
                    unknown = [f for f in current.flags if f not in FLAGS or current.language == "cpp"]
                    if unknown:
                        problems.append(f"{shown}:{number}: unknown word {unknown[0]!r} after "
                                        f"```{current.language} (only ```console illustrative and "
                                        f"```sh illustrative exist)")
            continue
        closes = (match and match["fence"][0] == current.fence[0]
                  and len(match["fence"]) >= len(current.fence) and not match["info"].strip())
        if closes:
            current.end = number
            blocks.append(current)
            current = None
            continue
        if (match and match["fence"] == current.fence and match["info"].strip()
                and len(match["indent"]) <= len(current.indent) + 3):
            problems.append(f"{shown}:{number}: a ```{match['info'].strip()} fence inside the "
                            f"```{current.language} block opened at line {current.line}: that block "
                            f"is missing its closing fence (to show a fence inside a block, open the "
                            f"block with a longer fence)")
        current.lines.append(raw[len(current.indent):] if raw.startswith(current.indent) else raw.lstrip())
    if current is not None:
        problems.append(f"{shown}:{current.line}: the ```{current.language} fence opened here is never "
                        f"closed")
        blocks.append(current)
    return blocks, problems


def read_blocks(path, root=None):
    shown = os.path.relpath(path, root) if root else path
    with open(path, encoding="utf-8") as f:
        return parse(path, f.read(), shown)


# ---------------------------------------------------------------------------------------------
# Commands of a block


class Command:
    def __init__(self, block, line, text):
        self.block = block
        self.line = line  # 1-based line of the markdown file
        self.text = text
        self.expected = None  # list of lines for console commands, None for sh commands
        self.status = 0
        self.output_lines = (0, 0)  # [first, last) indices in block.lines of the shown output


HEREDOC = re.compile(r"<<-?\s*(['\"]?)([A-Za-z_][A-Za-z0-9_]*)\1")


def join_continuations(lines, start):
    """The command starting at lines[start] with its backslash continuations and here-documents
    (up to their delimiter line), and the next index."""
    text = lines[start]
    index = start + 1
    while text.endswith("\\") and index < len(lines):
        text = text + "\n" + lines[index]
        index += 1
    for match in HEREDOC.finditer(text):
        delimiter = match.group(2)
        while index < len(lines):
            text = text + "\n" + lines[index]
            index += 1
            if lines[index - 1].strip() == delimiter:
                break
    return text, index


def commands_of(block):
    """The commands of a runnable block, and the problems of its layout."""
    commands, problems = [], []
    lines = block.lines
    base = block.line + 1  # markdown line of lines[0]
    index = 0
    if block.language == "sh":
        while index < len(lines):
            stripped = lines[index].strip()
            if not stripped or stripped.startswith("#"):
                index += 1
                continue
            text, after = join_continuations(lines, index)
            commands.append(Command(block, base + index, text))
            index = after
        return commands, problems
    while index < len(lines) and not lines[index].strip():
        index += 1
    if index < len(lines) and not lines[index].startswith("$ "):
        problems.append(f"{block.path}:{base + index}: output before the first command of the "
                        f"```console block at line {block.line} (commands start with \"$ \")")
    while index < len(lines):
        if not lines[index].startswith("$ "):
            index += 1
            continue
        text, after = join_continuations(lines, index)
        command = Command(block, base + index, text[2:])
        end = after
        while end < len(lines) and not lines[end].startswith("$ "):
            end += 1
        expected = [line.rstrip() for line in lines[after:end]]
        while expected and not expected[-1]:
            expected.pop()
        if expected and EXIT_LINE.match(expected[-1]):
            command.status = int(EXIT_LINE.match(expected[-1]).group(1))
            expected.pop()
        command.expected = expected
        command.output_lines = (after, end)
        commands.append(command)
        index = end
    return commands, problems


def matches(expected, actual):
    """Whether the actual lines match the expected ones, a line "..." matching any number of lines."""
    positions = {0}  # the numbers of actual lines the expected lines so far can have consumed
    for line in expected:
        if not positions:
            return False
        if line == "...":
            positions = set(range(min(positions), len(actual) + 1))
        else:
            positions = {j + 1 for j in positions if j < len(actual) and actual[j] == line}
    return len(actual) in positions


# ---------------------------------------------------------------------------------------------
# Running


def limits(memory_kb):
    def apply():
        if memory_kb:
            resource.setrlimit(resource.RLIMIT_AS, (memory_kb * 1024, memory_kb * 1024))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))

    return apply


def run_command(command, folder, env, timeout, memory_kb):
    started = time.monotonic()
    process = subprocess.Popen(["bash", "--noprofile", "--norc", "-o", "pipefail", "-c", command.text],
                               cwd=folder, env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, start_new_session=True,
                               preexec_fn=limits(memory_kb))
    try:
        output, _ = process.communicate(timeout=timeout)
        status = process.returncode
        timed_out = False
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGKILL)
        output, _ = process.communicate()
        status = None
        timed_out = True
    text = output.decode("utf-8", errors="replace")
    actual = [line.rstrip() for line in text.splitlines()]
    while actual and not actual[-1]:
        actual.pop()
    return actual, status, timed_out, time.monotonic() - started


def quoted(text):
    return "\n".join("    " + line for line in text.splitlines())


def prepare_folder(source):
    folder = tempfile.mkdtemp(prefix="rmdp-docs-")
    for name in LINKED_FOLDERS:
        target = os.path.join(source, name)
        if os.path.exists(target):
            os.symlink(target, os.path.join(folder, name))
    return folder


def environment(paths):
    env = dict(os.environ)
    env["PATH"] = os.pathsep.join([os.path.abspath(p) for p in paths] + [env.get("PATH", "/usr/bin:/bin")])
    # The same messages and layout whatever the machine's locale or terminal.
    env["LC_ALL"] = "C.UTF-8"
    env["LANG"] = "C.UTF-8"
    env["TZ"] = "UTC"
    env["COLUMNS"] = "100"
    env["TERM"] = "dumb"
    for name in list(env):
        if name.startswith("RMDP_"):
            del env[name]
    return env


def run_file(args):
    shown_file = os.path.relpath(args.file, args.root) if args.root else args.file
    blocks, problems = read_blocks(args.file, args.root)
    for block in blocks:
        if block.runnable:
            cmds, layout = commands_of(block)
            problems.extend(layout)
    if problems:
        print("\n".join(problems))
        return 1
    commands = []
    for block in blocks:
        if block.runnable:
            commands.extend(commands_of(block)[0])
    if not commands:
        print(f"{shown_file}: no blocks to run")
        return 0
    folder = prepare_folder(os.path.abspath(args.source))
    env = environment(args.path)
    failures = 0
    updates = []  # (block, first, end, new lines)
    started = time.monotonic()
    try:
        for command in commands:
            actual, status, timed_out, seconds = run_command(command, folder, env, args.timeout,
                                                             args.memory_limit)
            where = f"{command.block.path}:{command.line}"
            if args.verbose:
                print(f"{where}: {seconds:.1f} s: {command.text.splitlines()[0]}")
            if timed_out:
                failures += 1
                print(f"{where}: FAILED: timed out after {args.timeout} s:\n{quoted(command.text)}\n"
                      f"  output so far:\n{quoted(chr(10).join(actual[-40:]))}\n")
                continue
            if command.expected is None:  # an sh command: it must succeed
                if status != 0:
                    failures += 1
                    print(f"{where}: FAILED: exit status {status}, expected 0:\n{quoted(command.text)}\n"
                          f"  output (last 40 lines):\n{quoted(chr(10).join(actual[-40:]))}\n")
                continue
            good_output = matches(command.expected, actual)
            if good_output and status == command.status:
                continue
            failures += 1
            message = [f"{where}: FAILED:\n{quoted(command.text)}"]
            if status != command.status:
                message.append(f"  exit status {status}, expected {command.status}"
                               + ("" if command.status else " (show another as a last line [exit N])"))
            if not good_output:
                diff = difflib.unified_diff(command.expected, actual, "shown in the docs", "actual output",
                                            lineterm="", n=2)
                message.append("  output differs ('...' in the docs matches any lines):")
                message.append(quoted("\n".join(diff)))
            print("\n".join(message) + "\n")
            new = list(actual) if not good_output else list(command.expected)
            if status != 0:
                new.append(f"[exit {status}]")
            first, end = command.output_lines
            updates.append((command.block, first, end, new))
    finally:
        if args.keep:
            print(f"the folder: {folder}")
        else:
            shutil.rmtree(folder, ignore_errors=True)
    seconds = time.monotonic() - started
    if args.update and updates:
        write_updates(args.file, updates)
        print(f"{shown_file}: wrote the actual output of {len(updates)} commands")
    if failures:
        print(f"{shown_file}: {failures} of {len(commands)} commands failed ({seconds:.1f} s)")
        return 1
    print(f"{shown_file}: {len(commands)} commands as documented ({seconds:.1f} s)")
    return 0


def write_updates(path, updates):
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    # From the bottom up, so that earlier line numbers stay valid.
    for block, first, end, new in sorted(updates, key=lambda u: (u[0].line, u[1]), reverse=True):
        start = block.line + first  # 0-based index in the file of block.lines[first]
        stop = block.line + end
        # Keep the empty lines that separate this output from the next command.
        old = lines[start:stop]
        trailing = 0
        while trailing < len(old) and not old[len(old) - 1 - trailing].strip():
            trailing += 1
        lines[start:stop] = [block.indent + line if line else line for line in new] + old[len(old) - trailing:]
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(lines))


# ---------------------------------------------------------------------------------------------
# Other modes


def fences(args):
    problems = []
    for path in args.files:
        problems.extend(read_blocks(path, args.root)[1])
    if problems:
        print("\n".join(problems))
        print(f"{len(problems)} problems with code fences")
        return 1
    print(f"the code fences of {len(args.files)} files are balanced and have a language")
    return 0


def runnable(args):
    for path in args.files:
        blocks, _ = read_blocks(path, args.root)
        if any(b.runnable for b in blocks):
            print(path)
    return 0


def snippet_name(path, block):
    stem = os.path.splitext(os.path.basename(path))[0]
    return f"{stem}_l{block.line}.cpp"


def snippets(args):
    """The C++ files the markdown files give: name -> contents."""
    result = {}
    for path in args.files:
        blocks, _ = read_blocks(path, args.root)
        for block in blocks:
            if block.language == "cpp" and block.end is not None:
                shown = block.path.replace("\\", "/").replace('"', "")
                text = f'#line {block.line + 1} "{shown}"\n' + "\n".join(block.lines) + "\n"
                result[snippet_name(path, block)] = text
    return result


def cpp(args):
    wanted = snippets(args)
    folder = args.out or args.check
    existing = set(os.listdir(folder)) if os.path.isdir(folder) else set()
    existing = {name for name in existing if name.endswith(".cpp")}
    if args.check:
        stale = sorted(name for name in wanted if name not in existing or read(os.path.join(folder, name)) != wanted[name])
        extra = sorted(existing - set(wanted))
        if stale or extra:
            print(f"{folder}: the extracted C++ snippets are stale (re-run cmake): "
                  f"changed or missing {stale}, no longer in the docs {extra}")
            return 1
        print(f"{len(wanted)} C++ snippets extracted as the docs have them")
        return 0
    os.makedirs(folder, exist_ok=True)
    for name in existing - set(wanted):
        os.remove(os.path.join(folder, name))
    for name, text in sorted(wanted.items()):
        target = os.path.join(folder, name)
        if read(target) != text:  # unchanged files keep their time stamp: no rebuild
            with open(target, "w", encoding="utf-8") as f:
                f.write(text)
        print(os.path.abspath(target))
    return 0


def read(path):
    try:
        with open(path, encoding="utf-8") as f:
            return f.read()
    except OSError:
        return None


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="mode", required=True)
    p = sub.add_parser("fences")
    p.add_argument("files", nargs="+")
    p.add_argument("--root", help="name files relative to this folder in messages")
    p.set_defaults(func=fences)
    p = sub.add_parser("run")
    p.add_argument("file")
    p.add_argument("--source", required=True, help="the source tree (its domains/, kb/, examples/)")
    p.add_argument("--path", action="append", default=[], help="a folder put first on PATH (repeatable)")
    p.add_argument("--timeout", type=float, default=120, help="seconds per command (default 120)")
    p.add_argument("--memory-limit", type=int, default=4000000,
                   help="address-space limit per command in KiB, 0 for none (default 4000000)")
    p.add_argument("--root", help="name files relative to this folder in messages")
    p.add_argument("--update", action="store_true", help="write the actual output into the file")
    p.add_argument("--keep", action="store_true", help="keep the temporary folder")
    p.add_argument("-v", "--verbose", action="store_true", help="print each command and its time")
    p.set_defaults(func=run_file)
    p = sub.add_parser("runnable")
    p.add_argument("files", nargs="*")
    p.add_argument("--root")
    p.set_defaults(func=runnable)
    p = sub.add_parser("cpp")
    group = p.add_mutually_exclusive_group(required=True)
    group.add_argument("--out", help="write the snippets into this folder")
    group.add_argument("--check", help="check that this folder holds the snippets the docs give")
    p.add_argument("files", nargs="*")
    p.add_argument("--root")
    p.set_defaults(func=cpp)
    args = parser.parse_args()
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
