"""docs/python.md: every ```python snippet runs, in order, in one namespace, from the source tree."""

import os
import re

from conftest import SOURCE_DIR

SNIPPET = re.compile(r"^```python\n(.*?)^```", re.DOTALL | re.MULTILINE)


def test_every_snippet_of_the_python_guide_runs(capsys):
    text = (SOURCE_DIR / "docs" / "python.md").read_text(encoding="utf-8")
    snippets = SNIPPET.findall(text)
    assert snippets, "docs/python.md has no python snippet"
    namespace = {"__name__": "python_doc"}
    previous = os.getcwd()
    os.chdir(SOURCE_DIR)
    try:
        for number, code in enumerate(snippets, start=1):
            exec(compile(code, f"docs/python.md snippet {number}", "exec"), namespace)
    finally:
        os.chdir(previous)
