"""The stored sweep config (a results file's `sweep_config_toml`) is TOML that Python's tomllib
reads and that re-expands to the same run ids, whatever the string axis values hold: text that
looks like a number or a date, quotes, a backslash, unicode, a newline (issue 29: `3d`, `1.14`
were written bare and `a"b` unescaped, so the stored table no longer parsed). The runs' `axes/`
attributes hold each string itself."""
import json
import subprocess
import tomllib

import h5py

VALUES = ["3d", "1.14", 'a"b', "back\\slash", "ünïcödé ✈", "new\nline", " spaced ", "true",
          "1979-05-27", "[1, 2]"]


def toml_string(s):
    return json.dumps(s, ensure_ascii=False)  # a JSON string is a TOML basic string here


SWEEP = """[run]
controller = "px4-default"
[evaluation]
episodes = 1
trajectories = 0
[sweep]
name = {name}
[sweep.axes]
"render.ffmpeg" = [{values}]
[sweep.groups."two words"]
"reward.variant" = ["paper"]
[sweep.groups.dense]
"reward.variant" = ["dense"]
"""


def listed_ids(airpilot, path):
    r = subprocess.run([airpilot, "sweep", path, "--list", "--json"], capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stderr
    j = json.loads(r.stdout)
    return [run["id"] for run in j["runs"]], j["id"]


def test_the_stored_sweep_table_parses_and_re_expands_to_the_same_runs(airpilot, tmp_path):
    config = tmp_path / "odd.toml"
    config.write_text(SWEEP.format(name=toml_string('odd "name" \\ é'),
                                   values=", ".join(toml_string(v) for v in VALUES)))
    out = tmp_path / "odd.h5"
    r = subprocess.run([airpilot, "sweep", config, "--out", out, "--jobs", "2"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    with h5py.File(out) as f:
        stored = f["sweep_config_toml"][()].decode()
        run_ids = {int(g.attrs["index"]): run_id for run_id, g in f["runs"].items()}
        axes = {int(g.attrs["index"]): g["axes"].attrs["render.ffmpeg"] for g in f["runs"].values()}
    table = tomllib.loads(stored)  # parses at all (it did not)
    assert table["sweep"]["name"] == 'odd "name" \\ é'
    assert table["sweep"]["axes"]["render.ffmpeg"] == VALUES
    assert table["sweep"]["groups"]["two words"]["reward.variant"] == ["paper"]
    assert [axes[i].decode() if isinstance(axes[i], bytes) else axes[i]
            for i in sorted(axes)] == VALUES * 2  # each value itself, group by group

    ids, sweep_id = listed_ids(airpilot, config)
    assert ids == [run_ids[i] for i in sorted(run_ids)]
    again = tmp_path / "stored.toml"
    again.write_text(stored)
    assert listed_ids(airpilot, again) == (ids, sweep_id)
