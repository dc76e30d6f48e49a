#!/usr/bin/env python3
"""docs.checker: scripts/check_docs.py finds what it is there to find, on small markdown files.

usage: test_check_docs.py CHECKER
"""

import os
import subprocess
import sys
import tempfile
import unittest

CHECKER = None
FENCE = "```"


class CheckerTest(unittest.TestCase):
    def setUp(self):
        self.folder = tempfile.TemporaryDirectory(prefix="check-docs-test-")
        self.root = self.folder.name
        # A source tree with the folders the checker links, and a program to put on PATH.
        for name in ("domains", "kb", "examples"):
            os.mkdir(os.path.join(self.root, name))
        with open(os.path.join(self.root, "domains", "a.rmdp"), "w") as f:
            f.write("domain\n")
        self.bin = os.path.join(self.root, "bin")
        os.mkdir(self.bin)
        program = os.path.join(self.bin, "rmdp")
        with open(program, "w") as f:
            f.write('#!/bin/sh\necho "fake rmdp $*"\necho "to stderr" >&2\nexit "${RMDP_FAKE_EXIT:-0}"\n')
        os.chmod(program, 0o755)

    def tearDown(self):
        self.folder.cleanup()

    def markdown(self, text, name="doc.md"):
        path = os.path.join(self.root, name)
        with open(path, "w") as f:
            f.write(text.replace("FENCE", FENCE))
        return path

    def check(self, *args):
        result = subprocess.run([sys.executable, CHECKER, *args], stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True, timeout=60)
        return result.returncode, result.stdout

    def run_doc(self, text, *extra):
        path = self.markdown(text)
        return self.check("run", path, "--source", self.root, "--root", self.root, "--path", self.bin,
                          *extra)

    # fences

    def test_balanced_fences_pass(self):
        path = self.markdown("a\n\nFENCEtext\nx\nFENCE\n\n````markdown\nFENCEsh\nls\nFENCE\n````\n")
        self.assertEqual(self.check("fences", path)[0], 0)

    def test_unclosed_fence_is_named_with_its_line(self):
        status, out = self.check("fences", self.markdown("a\n\nFENCEtext\nx\n"), "--root", self.root)
        self.assertEqual(status, 1)
        self.assertIn("doc.md:3: the ```text fence opened here is never closed", out)

    def test_fence_without_language(self):
        status, out = self.check("fences", self.markdown("FENCE\nx\nFENCE\n"), "--root", self.root)
        self.assertEqual(status, 1)
        self.assertIn("doc.md:1: a fence without a language", out)

    def test_block_swallowing_the_next_opening_fence(self):
        text = "FENCEsh\nls\n\nFENCEconsole\n$ ls\nFENCE\n"
        status, out = self.check("fences", self.markdown(text), "--root", self.root)
        self.assertEqual(status, 1)
        self.assertIn("doc.md:4: a ```console fence inside the ```sh block opened at line 1", out)

    def test_unknown_flag(self):
        status, out = self.check("fences", self.markdown("FENCEsh illustrated\nls\nFENCE\n"))
        self.assertEqual(status, 1)
        self.assertIn("unknown word 'illustrated'", out)

    # console blocks

    def test_console_output_as_shown(self):
        text = "FENCEconsole\n$ rmdp check domains/a.rmdp\nfake rmdp check domains/a.rmdp\nto stderr\nFENCE\n"
        status, out = self.run_doc(text)
        self.assertEqual(status, 0, out)

    def test_console_output_differs(self):
        text = "x\n\nFENCEconsole\n$ echo one\ntwo\nFENCE\n"
        status, out = self.run_doc(text)
        self.assertEqual(status, 1)
        self.assertIn("doc.md:4: FAILED", out)
        self.assertIn("-two", out)
        self.assertIn("+one", out)

    def test_elision_and_trailing_spaces(self):
        text = "FENCEconsole\n$ printf 'a  \\nb\\nc\\nd\\n'\na\n...\nd\nFENCE\n"
        self.assertEqual(self.run_doc(text)[0], 0)
        text = "FENCEconsole\n$ printf 'a\\nb\\n'\na\n...\nc\nFENCE\n"
        self.assertEqual(self.run_doc(text)[0], 1)

    def test_exit_status(self):
        self.assertEqual(self.run_doc("FENCEconsole\n$ echo no; exit 3\nno\n[exit 3]\nFENCE\n")[0], 0)
        status, out = self.run_doc("FENCEconsole\n$ echo no; exit 3\nno\nFENCE\n")
        self.assertEqual(status, 1)
        self.assertIn("exit status 3, expected 0", out)
        status, out = self.run_doc("FENCEconsole\n$ true\n[exit 1]\nFENCE\n")
        self.assertEqual(status, 1)
        self.assertIn("exit status 0, expected 1", out)

    def test_commands_of_a_file_share_the_folder_in_order(self):
        text = ("FENCEsh\necho hello > f.txt\nFENCE\n\ntext\n\n"
                "FENCEconsole\n$ cat f.txt\nhello\n$ test -L domains && test -L kb && test -L examples\n"
                "$ cat domains/a.rmdp\ndomain\nFENCE\n")
        status, out = self.run_doc(text)
        self.assertEqual(status, 0, out)

    def test_here_document_and_continuation(self):
        text = ("FENCEconsole\n$ cat > x.toml <<'EOF'\n$ not a command\nEOF\n$ wc -l < x.toml\n1\n"
                "$ echo a \\\n  b\na b\nFENCE\n")
        status, out = self.run_doc(text)
        self.assertEqual(status, 0, out)

    def test_output_before_the_first_command(self):
        status, out = self.run_doc("FENCEconsole\noutput\n$ true\nFENCE\n")
        self.assertEqual(status, 1)
        self.assertIn("output before the first command", out)

    def test_update_writes_the_actual_output(self):
        path = self.markdown("FENCEconsole\n$ echo new; exit 2\nold\n\n$ echo same\nsame\nFENCE\n")
        status, _ = self.check("run", path, "--source", self.root, "--update")
        self.assertEqual(status, 1)
        with open(path) as f:
            self.assertEqual(f.read(), "```console\n$ echo new; exit 2\nnew\n[exit 2]\n\n$ echo same\nsame\n```\n")
        self.assertEqual(self.check("run", path, "--source", self.root)[0], 0)

    # sh blocks

    def test_sh_commands_must_succeed(self):
        self.assertEqual(self.run_doc("FENCEsh\n# a comment\n\nrmdp x   # a comment\nFENCE\n")[0], 0)
        status, out = self.run_doc("FENCEsh\ntrue\nRMDP_FAKE_EXIT=4 rmdp y\nFENCE\n")
        self.assertEqual(status, 1)
        self.assertIn("doc.md:3: FAILED: exit status 4, expected 0", out)
        self.assertIn("fake rmdp y", out)

    def test_illustrative_blocks_are_not_run(self):
        text = "FENCEsh illustrative\nfalse\nFENCE\n\nFENCEconsole illustrative\n$ false\nFENCE\n"
        status, out = self.run_doc(text)
        self.assertEqual(status, 0, out)
        self.assertIn("no blocks to run", out)
        self.assertEqual(self.check("runnable", self.markdown(text))[1], "")

    def test_timeout(self):
        status, out = self.run_doc("FENCEsh\nsleep 30\nFENCE\n", "--timeout", "1")
        self.assertEqual(status, 1)
        self.assertIn("timed out after 1.0 s", out)

    # cpp blocks

    def test_cpp_blocks_are_extracted_with_their_line(self):
        path = self.markdown("t\n\nFENCEcpp\nint main() {}\nFENCE\n", name="guide.md")
        out_dir = os.path.join(self.root, "snippets")
        status, out = self.check("cpp", "--out", out_dir, "--root", self.root, path)
        self.assertEqual(status, 0, out)
        with open(os.path.join(out_dir, "guide_l3.cpp")) as f:
            self.assertEqual(f.read(), '#line 4 "guide.md"\nint main() {}\n')
        self.assertEqual(self.check("cpp", "--check", out_dir, "--root", self.root, path)[0], 0)
        self.markdown("t\n\nFENCEcpp\nint main() { return 1; }\nFENCE\n", name="guide.md")
        status, out = self.check("cpp", "--check", out_dir, "--root", self.root, path)
        self.assertEqual(status, 1)
        self.assertIn("stale", out)


if __name__ == "__main__":
    CHECKER = sys.argv.pop(1)
    unittest.main(verbosity=1)
