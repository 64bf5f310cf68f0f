"""docs/python.md's complete example, extracted and run, so the guide cannot rot."""
import os
import re
import subprocess
import sys
import unittest

DOC = os.path.join(os.environ["LABECOP_SOURCE_DIR"], "docs", "python.md")


def complete_example():
    with open(DOC, encoding="utf-8") as f:
        text = f.read()
    section = text.split("\n## A complete example\n", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, re.S)
    if len(blocks) != 1:
        raise AssertionError(f"docs/python.md, A complete example: {len(blocks)} python blocks, "
                             "expected 1")
    return blocks[0]


class DocsExampleTest(unittest.TestCase):
    def test_complete_example_runs(self):
        p = subprocess.run([sys.executable, "-c", complete_example()], capture_output=True,
                           text=True, timeout=120)
        self.assertEqual(p.returncode, 0, p.stderr)
        lines = p.stdout.splitlines()
        self.assertRegex(lines[0], r"^step 0: (listen|open-left|open-right)")
        self.assertRegex(lines[-2], r"^tiger (left|right), discounted return -?\d+\.\d\d$")
        self.assertRegex(lines[-1], r"^10 runs: mean -?\d+\.\d\d ± \d+\.\d\d$")
        # Listening first is the only sensible start: opening blind loses 45 on average.
        self.assertTrue(lines[0].startswith("step 0: listen"), lines[0])


if __name__ == "__main__":
    unittest.main()
