#!/usr/bin/env python3
"""docs.splice: scripts/splice_fragments.py puts the fragments where the markers are, detects a
changed number in --check mode, and names FILE:LINE of every malformed layout.

usage: test_splice_fragments.py SPLICER [DOC.md FRAGMENTS.md]

With DOC.md and FRAGMENTS.md (docs/reproduction.md and tests/docs/data/reproduction_fragments.md)
it also checks that the doc holds a marker for every fragment the claims program writes for the
navigation study and for the sensitivity study of its variants, and no other.
"""

import os
import shutil
import subprocess
import sys
import tempfile
import unittest

SPLICER = None
DOC = None
FRAGMENTS = None

TABLE_DOC = """# Numbers

Prose before, kept.

<!-- begin generated numbers -->
| goal | V* |
|---|---|
| 4 | 0.41074 |
<!-- end generated numbers -->

Prose between, kept.

<!-- begin generated claims -->
old claims
<!-- end generated claims -->
The end.
"""

TABLE_FRAGMENTS = """<!-- begin generated numbers -->
| goal | V* |
|---|---|
| 4 | 0.41074 |
<!-- end generated numbers -->

<!-- begin generated claims -->
| claim | holds? |
|---|---|
| faster | yes |
<!-- end generated claims -->
"""


class SpliceTest(unittest.TestCase):
    def setUp(self):
        self.folder = tempfile.TemporaryDirectory(prefix="splice-test-")
        self.root = self.folder.name

    def tearDown(self):
        self.folder.cleanup()

    def write(self, name, text):
        path = os.path.join(self.root, name)
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
        return path

    def read(self, name):
        with open(os.path.join(self.root, name), encoding="utf-8") as f:
            return f.read()

    def splice(self, *args):
        result = subprocess.run([sys.executable, SPLICER, "--root", self.root, *args],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=60)
        return result.returncode, result.stdout

    def test_regions_are_replaced_and_the_prose_kept(self):
        doc = self.write("doc.md", TABLE_DOC)
        fragments = self.write("fragments.md", TABLE_FRAGMENTS)
        status, out = self.splice("--fragments", fragments, doc)
        self.assertEqual(status, 0, out)
        self.assertEqual(self.read("doc.md"), TABLE_DOC.replace(
            "old claims\n", "| claim | holds? |\n|---|---|\n| faster | yes |\n"))
        self.assertIn("doc.md: 2 generated blocks written", out)
        # Splicing again changes nothing, and --check agrees.
        status, out = self.splice("--fragments", fragments, doc)
        self.assertEqual((status, "1 files as generated (2 generated blocks)" in out), (0, True), out)
        self.assertEqual(self.splice("--check", "--fragments", fragments, doc)[0], 0)

    def test_check_detects_a_changed_number_and_writes_nothing(self):
        doc = self.write("doc.md", TABLE_DOC.replace("old claims\n", "| claim | holds? |\n|---|---|\n"
                                                                     "| faster | yes |\n"))
        before = self.read("doc.md")
        fragments = self.write("fragments.md", TABLE_FRAGMENTS.replace("0.41074", "0.41075"))
        status, out = self.splice("--check", "--fragments", fragments, doc)
        self.assertEqual(status, 1, out)
        self.assertIn("--- a/doc.md\n+++ b/doc.md\n", out)
        self.assertIn("\n-| 4 | 0.41074 |\n+| 4 | 0.41075 |\n", out)
        self.assertIn("1 of 1 files differ from the fragments", out)
        self.assertEqual(self.read("doc.md"), before)

    def test_several_fragments_files_and_docs(self):
        one = self.write("one.md", "<!-- begin generated a -->\nx\n<!-- end generated a -->\n")
        two = self.write("two.md", "t\n<!-- begin generated b -->\n<!-- end generated b -->\n")
        first = self.write("f1.md", "<!-- begin generated a -->\nA\n<!-- end generated a -->\n")
        second = self.write("f2.md", "\n<!-- begin generated b -->\nB1\nB2\n<!-- end generated b -->\n\n")
        status, out = self.splice("--fragments", first, "--fragments", second, one, two)
        self.assertEqual(status, 0, out)
        self.assertEqual(self.read("one.md"), "<!-- begin generated a -->\nA\n<!-- end generated a -->\n")
        self.assertEqual(self.read("two.md"), "t\n<!-- begin generated b -->\nB1\nB2\n<!-- end generated b -->\n")

    def test_markers_inside_a_code_fence_are_text(self):
        text = "```text\n<!-- begin generated shown -->\n```\n<!-- begin generated a -->\n<!-- end generated a -->\n"
        doc = self.write("doc.md", text)
        fragments = self.write("f.md", "<!-- begin generated a -->\nA\n<!-- end generated a -->\n")
        status, out = self.splice("--fragments", fragments, doc)
        self.assertEqual(status, 0, out)
        self.assertIn("<!-- begin generated shown -->\n```\n<!-- begin generated a -->\nA\n", self.read("doc.md"))

    def assert_problem(self, doc_text, fragments_text, expected):
        doc = self.write("doc.md", doc_text)
        fragments = self.write("fragments.md", fragments_text)
        status, out = self.splice("--fragments", fragments, doc)
        self.assertEqual(status, 1, out)
        self.assertIn(expected, out)
        self.assertIn("nothing written", out)
        self.assertEqual(self.read("doc.md"), doc_text)

    def test_a_marker_without_a_fragment(self):
        self.assert_problem(TABLE_DOC + "\n<!-- begin generated extra -->\n<!-- end generated extra -->\n",
                            TABLE_FRAGMENTS, "doc.md:18: no fragment 'extra' in fragments.md")

    def test_a_fragment_without_a_marker(self):
        self.assert_problem(TABLE_DOC, TABLE_FRAGMENTS + "<!-- begin generated spare -->\n"
                                                         "<!-- end generated spare -->\n",
                            "fragments.md:12: the fragment 'spare' has no marker in the markdown files given")

    def test_an_unclosed_block(self):
        self.assert_problem(TABLE_DOC.replace("<!-- end generated claims -->\n", ""), TABLE_FRAGMENTS,
                            "doc.md:13: the block 'claims' opened here is never closed")

    def test_a_begin_inside_a_block(self):
        self.assert_problem(TABLE_DOC.replace("<!-- end generated numbers -->\n", ""), TABLE_FRAGMENTS,
                            "doc.md:12: begin marker of 'claims' inside the block 'numbers' opened at line 5")

    def test_an_end_without_begin(self):
        self.assert_problem(TABLE_DOC + "<!-- end generated claims -->\n", TABLE_FRAGMENTS,
                            "doc.md:17: end marker of 'claims' without a begin marker")

    def test_an_end_of_another_block(self):
        self.assert_problem(TABLE_DOC.replace("<!-- end generated numbers -->", "<!-- end generated claims -->"),
                            TABLE_FRAGMENTS, "doc.md:9: end marker of 'claims' closes the block 'numbers' "
                                             "opened at line 5")

    def test_a_malformed_marker(self):
        self.assert_problem(TABLE_DOC.replace("<!-- begin generated claims -->", "<!-- begin generated -->"),
                            TABLE_FRAGMENTS, "doc.md:13: a begin marker without a valid NAME")
        self.assert_problem(TABLE_DOC.replace("<!-- end generated claims -->", "<!-- end generated claims"),
                            TABLE_FRAGMENTS, "doc.md:15: a malformed marker")

    def test_a_fragment_given_twice(self):
        self.assert_problem(TABLE_DOC, TABLE_FRAGMENTS + "<!-- begin generated numbers -->\n"
                                                         "<!-- end generated numbers -->\n",
                            "fragments.md:12: a second fragment 'numbers' (the first is at fragments.md:1)")

    def test_text_outside_the_blocks_of_a_fragments_file(self):
        self.assert_problem(TABLE_DOC, TABLE_FRAGMENTS.replace("\n\n", "\nstray\n"),
                            "fragments.md:6: text outside the generated blocks of a fragments file")

    def test_the_doc_has_a_marker_for_every_fragment(self):
        if DOC is None:
            self.skipTest("no DOC.md and FRAGMENTS.md given")
        copy = os.path.join(self.root, os.path.basename(DOC))
        shutil.copyfile(DOC, copy)
        status, out = self.splice("--fragments", FRAGMENTS, copy)
        self.assertEqual(status, 0, out)


if __name__ == "__main__":
    SPLICER = sys.argv.pop(1)
    if len(sys.argv) > 2 and not sys.argv[1].startswith("-"):
        DOC = sys.argv.pop(1)
        FRAGMENTS = sys.argv.pop(1)
    unittest.main(verbosity=1)
