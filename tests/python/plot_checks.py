"""What the labecop.plot tests share: the fixtures in plot_fixtures/ (made by
plot_fixtures/make_fixtures.sh), their summaries, and the check that a figure's PNG holds a
picture."""
import json
import os
import tempfile
import unittest

import matplotlib

matplotlib.use("Agg")
import matplotlib.image  # noqa: E402

from labecop import plot  # noqa: E402

FIXTURES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "plot_fixtures")


def fixture(name):
    return os.path.join(FIXTURES, name)


def summary_rows(path):
    with open(path) as f:
        records = [json.loads(line) for line in f]
    return [r for r in records if r["type"] == "summary"][-1]["results"]


class PngCheck(unittest.TestCase):
    def assert_drawn(self, fig):
        """Saves fig as PNG and checks that the PNG holds a picture, not a blank."""
        with tempfile.TemporaryDirectory() as tmp:
            (png,) = plot.save(fig, os.path.join(tmp, "figure.png"))
            pixels = matplotlib.image.imread(png)[:, :, :3]
        width, height = fig.get_size_inches() * 100
        self.assertEqual(pixels.shape[:2], (round(height), round(width)))
        ink = (pixels.sum(axis=2) < 2.9).mean()  # share of pixels that are not white
        self.assertGreater(ink, 0.02)
        self.assertLess(ink, 0.9)
        coloured = (pixels.max(axis=2) - pixels.min(axis=2) > 0.2).mean()
        self.assertGreater(coloured, 0.002)


def summary_rows_csv(path):
    with open(path) as f:
        line = [line for line in f if line.startswith("# summary ")][-1]
    return json.loads(line[len("# summary "):])["results"]


