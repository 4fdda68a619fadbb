"""An airframe of one's own is a folder of data (models/airframes/README.md): a copy of the
Clover's with another mass, through config only, flies; no C++ changes for a new airframe."""
import json
import subprocess


def eval_json(airpilot, *sets):
    args = [airpilot, "eval", "--controller", "px4-default", "--episodes", "2", "--json"]
    for s in sets:
        args += ["--set", s]
    r = subprocess.run([str(a) for a in args], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def test_a_copied_airframe_with_another_mass_flies_through_config_only(airpilot, airframe_copy):
    # 2.5 kg, its hover keyframe m g / 4 per rotor, and a PX4 hover thrust of its own.
    heavy = airframe_copy(
        "heavy", mjcf={'mass="1.5"': 'mass="2.5"',
                       'ctrl="3.67875 3.67875 3.67875 3.67875"': 'ctrl="6.13125 6.13125 6.13125 6.13125"'},
        toml={"MPC_THR_HOVER = 0.5": "MPC_THR_HOVER = 0.7"})
    shipped = eval_json(airpilot)
    mine = eval_json(airpilot, f"model.airframe_dir={heavy}")
    assert mine["success_rate"] == 1 and shipped["success_rate"] == 1
    assert mine["energy_j"] > 1.4 * shipped["energy_j"]  # 2.5 kg against 1.5 kg, the same legs
    # The airframe's [px4] is the cascade's default for it; a --set still wins.
    r = subprocess.run([airpilot, "config", "--set", f"model.airframe_dir={heavy}"],
                       capture_output=True, text=True, check=True)
    assert "\nMPC_THR_HOVER = 0.7\n" in r.stdout
    r = subprocess.run([airpilot, "config", "--set", f"model.airframe_dir={heavy}", "--set",
                        "cascade.MPC_THR_HOVER=0.6"], capture_output=True, text=True, check=True)
    assert "\nMPC_THR_HOVER = 0.6\n" in r.stdout
    # The same drone flown in a room: the room's airframe.xml is the copy's MJCF.
    room = eval_json(airpilot, f"model.airframe_dir={heavy}", "model.path=models/scenes/empty_lab.xml")
    assert room["energy_j"] > 1.4 * eval_json(airpilot, "model.path=models/scenes/empty_lab.xml")["energy_j"]
