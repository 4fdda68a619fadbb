"""The dependency rule of DESIGN.md, checked on every #include of the source tree.

The build enforces the rule too (each library sees only the staged headers of what it links), but
a library that links too much would pass the build: this table is the rule itself, so a forbidden
include fails here even then. Tests and benchmarks may include what the folder they test may.
"""

import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parents[2]
SOURCE_FOLDERS = ("common", "envs", "agents", "experiments", "python", "mavlink")

# Folder -> the project folders its files may include (besides itself). Longest prefix wins.
ALLOWED = {
    "common": [],
    "envs/core": ["common"],
    "envs/control": ["common"],
    "envs/disturbances": ["common"],
    "envs": ["common", "envs/core", "envs/control", "envs/disturbances"],
    "envs/pendulum": ["common", "envs/core"],
    "envs/render": ["common", "envs/core", "envs/control", "envs/disturbances", "envs"],
    # The tasks beyond the paper's (the track task): the drone and the shared task code.
    "envs/track": ["common", "envs/core", "envs/control", "envs/disturbances", "envs"],
    "agents/nn": ["common"],
    "agents/ppo": ["common", "agents/nn", "envs/core"],
    "agents/baselines": ["common", "envs/core"],
    "agents/planning": ["common"],
    # The MAVLink codec and links: the standard library and POSIX only (DESIGN.md's MAVLink
    # room; the fly bridge and the sitl vehicle will add common, envs and the controllers).
    "mavlink": [],
    "mavlink/sitl": ["common", "envs/core", "envs/control", "envs/disturbances", "envs", "mavlink"],
    # The fly bridge: the env's observation code, the controllers' interface and the planner's
    # waypoint logic (the one NextWaypoint that `airpilot mission` uses too).
    "mavlink/fly": ["common", "envs/core", "envs/control", "envs/disturbances", "envs",
                    "agents/baselines", "agents/planning", "mavlink"],
}
BELOW_EXPERIMENTS = ["common", "envs", "agents"]
EXPERIMENT_ROOMS = ["config", "hdf5", "run", "results", "sweep", "cli"]  # bottom up
for i, room in enumerate(EXPERIMENT_ROOMS):
    ALLOWED[f"experiments/{room}"] = BELOW_EXPERIMENTS + [
        f"experiments/{r}" for r in EXPERIMENT_ROOMS[:i]]
# The command line's links and the sitl vehicle (airpilot sitl, fly).
ALLOWED["experiments/cli"] += ["mavlink"]
ALLOWED["python"] = BELOW_EXPERIMENTS + ["experiments"]
# The HDF5 layer knows nothing of the project but its dependency-free pieces (the atomic write).
ALLOWED["experiments/hdf5"] = ["common"]

# Tests may also include GoogleTest and, for PPO, the pendulum they learn on.
TEST_EXTRA = {"agents/ppo": ["envs/pendulum"]}

# System headers that only some layers may use: MuJoCo, GL and the file/CLI libraries.
EXTERNAL = {
    "mujoco/": ["envs", "experiments", "python", "models"],  # models/: MuJoCo only (DESIGN.md)
    "GL/": ["envs/render"],
    "EGL/": ["envs/render"],
    "png.h": ["envs/render"],
    "hdf5.h": ["experiments/hdf5"],
    "zlib.h": ["experiments/hdf5", "experiments/run"],  # the CRC-32 of seals and checkpoints
    "toml++/": ["experiments"],
    "CLI/": ["experiments/cli"],
    "spdlog/": ["experiments"],
    "fmt/": ["experiments"],
    "nlohmann/": ["experiments/results"],
    "pybind11/": ["python"],
}
# Eigen-only layers: besides the standard library, nothing but Eigen.
EIGEN_ONLY = ["common", "envs/core", "envs/control", "envs/disturbances", "agents"]

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.M)


def folder_of(path):
    rel = path.relative_to(ROOT).parent.as_posix()
    if rel.startswith("tests/"):
        rel = rel[len("tests/"):]
    return rel


def rule_for(folder, table):
    best = None
    for key in table:
        if folder == key or folder.startswith(key + "/"):
            if best is None or len(key) > len(best):
                best = key
    return best


def sources():
    for top in SOURCE_FOLDERS + ("tests",):
        for path in sorted((ROOT / top).rglob("*")):
            if path.suffix in (".h", ".cc") and "data" not in path.parts \
                    and "node_modules" not in path.parts:
                yield path


def violations():
    found = []
    for path in sources():
        folder = folder_of(path)
        is_test = path.relative_to(ROOT).parts[0] == "tests"
        rule = rule_for(folder, ALLOWED)
        for kind, name in INCLUDE.findall(path.read_text()):
            where = f"{path.relative_to(ROOT)}: #include {name}"
            if kind == '"':
                target = pathlib.PurePosixPath(name).parent.as_posix()
                if target.startswith("tests/") or name == "airpilot_git_commit.h":
                    continue
                # A bare name is a file beside this one (the Python module's sources, which are
                # no staged library, include each other so).
                own = rule and (target in (".", folder) or target == rule
                                or folder.startswith(target + "/"))
                if rule is None or own:
                    continue
                allowed = ALLOWED[rule] + (TEST_EXTRA.get(rule, []) if is_test else [])
                if not any(target == a or target.startswith(a + "/") for a in allowed):
                    found.append(f"{where} ({rule} may include only {allowed or 'itself'})")
            elif is_test and name.startswith(("gtest/", "gmock/")):
                continue
            elif rule_for(folder, {k: 0 for k in EIGEN_ONLY}) and "/" in name \
                    and not name.startswith(("Eigen/", "sys/")):
                found.append(f"{where} ({folder} may use Eigen and the standard library only)")
            else:
                for prefix, layers in EXTERNAL.items():
                    if name.startswith(prefix) and not any(
                            folder == l or folder.startswith(l + "/") for l in layers):
                        found.append(f"{where} (only {layers} may use {prefix})")
    return found


def test_every_include_follows_the_dependency_rule():
    assert violations() == []


def test_the_rule_table_catches_a_forbidden_include(tmp_path, monkeypatch):
    # The checker itself must see a violation: a control law including MuJoCo and the PPO agent.
    fake = ROOT / "envs" / "control" / "zz_layering_probe.h"
    fake.write_text('#include <mujoco/mujoco.h>\n#include "agents/ppo/ppo_trainer.h"\n')
    try:
        found = [v for v in violations() if "zz_layering_probe" in v]
    finally:
        fake.unlink()
    assert len(found) == 2, found
