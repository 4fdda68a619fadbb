"""`airpilot report --format csv` is RFC 4180 CSV (LF line ends): read back with pandas (and
Python's csv module) on a sweep with a vector axis and a string value holding a comma, a quote and
a newline, every row has the header's number of fields and every value equals the report's JSON.
Before, nothing was quoted: a vector value gave rows of 8 fields under a 6-field header and a
newline split a row."""
import csv
import io
import json
import math
import subprocess

import pandas as pd

ODD = 'ff,"mpeg"\nx'

SWEEP = """[run]
controller = "px4-default"
[evaluation]
episodes = 1
trajectories = 0
targets = "fixed"
[sweep]
name = "csv"
seeds = 2
[sweep.axes]
"evaluation.target" = [[5, 5, 1.5], [4, 4.5, 2]]
"render.ffmpeg" = ["ff,\\"mpeg\\"\\nx", "ffmpeg"]
"""


def test_the_csv_report_reads_back_with_pandas(airpilot, tmp_path):
    config = tmp_path / "csv.toml"
    config.write_text(SWEEP)
    out = tmp_path / "csv.h5"
    r = subprocess.run([airpilot, "sweep", config, "--out", out], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    report = subprocess.run([airpilot, "report", out, "--format", "csv"], capture_output=True)
    assert report.returncode == 0, report.stderr
    text = report.stdout.decode()
    assert "\r" not in text  # LF line ends, CR only inside a quoted value (none here)
    rows = list(csv.reader(io.StringIO(text, newline="")))
    header = rows[0]
    assert header == ["run.controller", "evaluation.target", "render.ffmpeg", "metric", "mean",
                      "ci95", "n"]
    assert all(len(row) == len(header) for row in rows), [len(row) for row in rows]

    frame = pd.read_csv(io.StringIO(text), dtype=str, keep_default_na=False)
    assert list(frame.columns) == header
    groups = json.loads(subprocess.run([airpilot, "report", out, "--json"], capture_output=True,
                                       check=True).stdout)["groups"]
    assert len(groups) == 4  # 2 targets x 2 ffmpeg values, the seeds averaged
    expected = [(g["keys"], metric, m) for g in groups for metric, m in g["metrics"].items()]
    assert len(frame) == len(expected)
    for (_, row), (keys, metric, m) in zip(frame.iterrows(), expected):
        assert {k: row[k] for k in keys} == keys
        assert row["metric"] == metric
        for column in ("mean", "ci95"):
            want = m[column]
            got = float(row[column])
            assert (want is None and not math.isfinite(got)) or got == want, (row, m)
        assert int(row["n"]) == m["n"]
    assert set(frame["render.ffmpeg"]) == {ODD, "ffmpeg"}
    assert len(set(frame["evaluation.target"])) == 2
    assert all("," in v for v in frame["evaluation.target"])
