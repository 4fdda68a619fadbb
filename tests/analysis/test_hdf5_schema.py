"""The results file read with h5py and pandas alone, as docs/hdf5.md describes it."""
import h5py
import numpy as np
import pandas as pd


def test_schema_is_self_describing(tiny_results):
    with h5py.File(tiny_results, "r") as f:
        assert f.attrs["format"] == "airpilot-results"
        assert f.attrs["format_version"] == 1
        for key in ("sweep_id", "sweep_name", "software_version", "git_commit", "shard", "runs_planned"):
            assert key in f.attrs
        assert "[sweep]" in f["sweep_config_toml"][()].decode()
        assert len(f["runs"]) == 6
        datasets = []
        f.visititems(lambda name, o: datasets.append((name, o)) if isinstance(o, h5py.Dataset) else None)
        for name, d in datasets:
            if d.dtype.kind in "OSU":  # text: config_toml, inputs
                continue
            assert "units" in d.attrs, name  # every numeric dataset carries its units
            assert d.chunks is not None and d.compression == "gzip", name
        for run_id, g in f["runs"].items():
            assert g.attrs["status"] == "complete"
            assert g.attrs["id"] == run_id
            assert "[run]" in g["config_toml"][()].decode()
            # The files the run read besides its config: "HASH NAME" lines, the MJCF first.
            inputs = g["inputs"][()].decode().splitlines()
            assert inputs and all(len(line.split(" ", 1)[0]) == 16 for line in inputs), inputs
            traj = g["trajectories/leg_0"]
            n = traj["time"].shape[0]
            assert traj["position"].shape == (n, 3) and traj["attitude"].shape == (n, 4)
            assert traj["position"].attrs["units"] == "m"
            q = traj["attitude"][()]
            assert np.allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-9)


def test_tables_load_into_pandas(tiny_results):
    with h5py.File(tiny_results, "r") as f:
        run = next(g for g in f["runs"].values() if g.attrs["controller"] == "airpilot")
        legs = run["evaluation/legs"]
        frame = pd.DataFrame({c: legs[c][()] for c in legs.attrs["columns"].split(",")})
        assert len(frame) == 2 and "effective_speed_mps" in frame
        updates = pd.DataFrame({k: v[()] for k, v in run["training/updates"].items()})
        assert (updates["timesteps"].diff().dropna() > 0).all()
        summary = dict(run["evaluation/summary"].attrs)
        assert np.isclose(summary["effective_speed_mps"], frame["effective_speed_mps"].mean())
