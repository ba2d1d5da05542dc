#!/usr/bin/python3
"""End to end: a small real campaign through a local graspd writes its report; headless Chromium
opens it with no network and no console errors, and the heat map and every trial's 3D scene
hold what the database says they should (links, contacts, cones, a mesh, pixels drawn).

  report_browser_test.py GRASPCTL GRASPD NODE_MODULES CHROMIUM
"""
import json
import os
import pathlib
import sqlite3
import subprocess
import sys
import tempfile
import unittest

HERE = pathlib.Path(__file__).resolve().parent
GRASPCTL, GRASPD, NODE_MODULES, CHROMIUM = sys.argv[1:5]
HAND_LINKS = 9  # palm + F1/F2 knuckle, proximal, distal + F3 proximal, distal
# At least this share of the canvas must show the object and the hand: a scene that failed
# to draw (or drew off screen) leaves only background and grid.
MIN_OBJECT_PIXELS = 0.005
MIN_HAND_PIXELS = 0.01


def run(args, **kwargs):
    return subprocess.run(args, capture_output=True, text=True, timeout=120, **kwargs)


class ReportInBrowserTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="graspd-report-")
        cls.dir = pathlib.Path(cls.tmp.name)
        cls.db = cls.dir / "small.sqlite"
        campaign = run([GRASPCTL, "--graspd", GRASPD, "campaign", str(HERE / "small_campaign.yaml"),
                        "--db", str(cls.db), "--progress", "none", "--no-summary"])
        assert campaign.returncode == 0, campaign.stderr
        cls.campaign_stderr = campaign.stderr
        cls.report = cls.dir / "small.html"  # the campaign's default report
        with sqlite3.connect(cls.db) as db:
            cls.rows = db.execute(
                "SELECT r.item_key, r.candidate_index, r.object, r.style, r.candidate, "
                "r.trajectory IS NOT NULL, r.outcome FROM results r JOIN work_items w "
                "ON w.key = r.item_key ORDER BY w.seq, r.candidate_index").fetchall()
            cls.cells = db.execute("SELECT DISTINCT object, style FROM work_items").fetchall()
        env = dict(os.environ, NODE_PATH=NODE_MODULES)
        inspect = run(["node", str(HERE / "inspect_report.cjs"), str(cls.report), CHROMIUM], env=env)
        assert inspect.returncode == 0, inspect.stderr
        cls.page = json.loads(inspect.stdout)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    # The campaign wrote its report by default and said where.
    def test_campaign_writes_the_report(self):
        self.assertTrue(self.report.is_file())
        self.assertIn(f"report: {self.report}", self.campaign_stderr)
        self.assertGreater(len(self.rows), 0, "the campaign produced no trials")

    # The page runs cleanly offline: no console errors, no script errors, no requests.
    def test_no_errors_and_no_network(self):
        self.assertEqual(self.page["consoleErrors"], [])
        self.assertEqual(self.page["pageErrors"], [])
        self.assertEqual(self.page["requests"], [])

    # One heat-map cell per object x style, filled where there were trials, with the rate the
    # database gives.
    def test_heat_map(self):
        report = self.page["report"]
        self.assertEqual(report["heatCells"], len(self.cells))
        expected = {}
        for _, _, obj, style, _, _, outcome in self.rows:
            held, trials = expected.get((obj, style), (0, 0))
            expected[(obj, style)] = (held + (outcome == "HELD"), trials + 1)
        self.assertEqual(report["filledHeatCells"], len(expected))
        for cell in report["heatRates"]:
            held, trials = expected[(cell["object"], cell["style"])]
            self.assertAlmostEqual(cell["rate"], held / trials)

    # The charts are there and have marks: histograms (epsilon, GWS volume, slip, time) and
    # the residual strips; one table row and one viewer link per trial.
    def test_charts_and_table(self):
        report = self.page["report"]
        self.assertGreaterEqual(report["charts"], 10)
        self.assertGreater(report["histogramBars"], 0)
        self.assertGreaterEqual(report["residualDots"], len(self.rows))
        self.assertEqual(report["trialRows"], len(self.rows))
        self.assertEqual(report["viewLinks"], sum(1 for r in self.rows if r[5]))

    # Each trial's scene, as three.js holds it: nine hand links and nine planned-hand links,
    # one marker, normal and friction cone per planned contact, a mesh, and pixels drawn.
    def test_every_viewer_scene(self):
        trials = self.page["trials"]
        self.assertEqual(len(trials), sum(1 for r in self.rows if r[5]))
        for key, index, obj, style, candidate, has_trajectory, _ in self.rows:
            if not has_trajectory:
                continue
            trial_id = f"{key[:12]}-{index}"
            with self.subTest(trial=trial_id, object=obj, style=style):
                stats = trials[trial_id]
                planned = len(json.loads(candidate).get("contacts", []))
                self.assertGreater(planned, 0)
                self.assertEqual(stats["trial"], trial_id)
                self.assertEqual(stats["handLinks"], HAND_LINKS)
                self.assertEqual(stats["plannedLinks"], HAND_LINKS)
                self.assertEqual(stats["plannedContacts"], planned)
                contacts = stats["plannedContacts"] + stats["realContacts"]
                self.assertEqual(stats["frictionCones"], contacts)
                self.assertEqual(stats["normals"], contacts)
                self.assertGreater(stats["objectTriangles"], 100)
                self.assertGreaterEqual(stats["framesDrawn"], 1)
                self.assertGreater(stats["lastFrameDrawCalls"], HAND_LINKS)
                self.assertGreater(stats["objectPixelFraction"], MIN_OBJECT_PIXELS)
                self.assertGreater(stats["darkPixelFraction"], MIN_HAND_PIXELS)

    # graspctl render writes a PNG of a trial, and a bad trial id is a usage error naming it.
    def test_render(self):
        png = self.dir / "grasp.png"
        rendered = run([GRASPCTL, "render", str(self.db), "#1", "-o", str(png), "--width", "480",
                        "--height", "360", "--chromium", CHROMIUM])
        self.assertEqual(rendered.returncode, 0, rendered.stderr)
        data = png.read_bytes()
        self.assertEqual(data[:8], b"\x89PNG\r\n\x1a\n")
        self.assertGreater(len(data), 10000)
        bad = run([GRASPCTL, "render", str(self.db), "nosuchtrial", "-o", str(png)])
        self.assertEqual(bad.returncode, 1)
        self.assertIn("trial 'nosuchtrial'", bad.stderr)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
