"""`airpilot fly` (experiments/cli/fly_command.cc, mavlink/fly/): bad input is refused (exit 2)
before anything is sent; against `airpilot sitl --lockstep` over loopback UDP it flies the leg
`airpilot eval` flies, with the same metrics, and against `sitl --speed 1` a trained policy
settles as fast as in lockstep; against a PX4 endpoint with faults
(mavlink_codec_tool vehicle, tests/mavlink/mavlink_codec_tool.cc) it stops and holds when
OFFBOARD is refused, the heartbeat stops, the telemetry stalls, the vehicle is outside the arena
or a signal comes (exit 1, naming why). Real processes, bounded waits."""
import json
import os
import select
import signal
import socket
import subprocess
import threading
import time
import tty

import pytest

TIMEOUT = 60


def run(*args, timeout=TIMEOUT, **kwargs):
    return subprocess.run([str(a) for a in args], capture_output=True, text=True, timeout=timeout,
                          stdin=subprocess.DEVNULL, **kwargs)


@pytest.fixture(scope="module")
def codec_tool(airpilot):
    path = os.path.join(os.path.dirname(airpilot), "mavlink_codec_tool")
    if not os.access(path, os.X_OK):
        pytest.fail(f"no {path}: build the mavlink_codec_tool target")
    return path


class Listener:
    """A UDP socket on 127.0.0.1 that `fly --link udp://...` sends to: it sees what was sent."""

    def __enter__(self):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.url = f"udp://127.0.0.1:{self.sock.getsockname()[1]}"
        return self

    def received(self):
        self.sock.settimeout(0.2)
        try:
            return self.sock.recvfrom(4096)[0]
        except socket.timeout:
            return None

    def __exit__(self, *exc):
        self.sock.close()


def test_fly_refuses_bad_links_naming_them(airpilot):
    for url, why in [("tcp://127.0.0.1:5760", "unknown scheme 'tcp'"),
                     ("serial:///dev/airpilot-no-such-tty:57600", "cannot open")]:
        r = run(airpilot, "fly", "--link", url, "--controller", "paper-pid", "--target",
                "5,5,1.5")
        assert r.returncode == 2, (url, r.stderr)
        assert url in r.stderr and why in r.stderr and "--link" in r.stderr, r.stderr
        assert r.stdout == ""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        url = f"udpin://127.0.0.1:{s.getsockname()[1]}"
        r = run(airpilot, "fly", "--link", url, "--controller", "paper-pid", "--target", "5,5,1.5")
    assert r.returncode == 2 and url in r.stderr and "cannot listen" in r.stderr, r.stderr


def test_fly_refuses_a_target_outside_the_arena_before_sending(airpilot):
    with Listener() as vehicle:
        r = run(airpilot, "fly", "--link", vehicle.url, "--controller", "paper-pid", "--target",
                "50,5,1.5")
        assert r.returncode == 2, r.stderr
        assert "--target" in r.stderr and "arena" in r.stderr, r.stderr
        assert vehicle.received() is None
        r = run(airpilot, "fly", "--link", vehicle.url, "--controller", "paper-pid", "--target",
                "5,5,1.5", "--rate", "10")
        assert r.returncode == 2 and "--rate 10" in r.stderr, r.stderr
        r = run(airpilot, "fly", "--link", vehicle.url, "--controller", "airpilot", "--target",
                "5,5,1.5")
        assert r.returncode == 2 and "--checkpoint" in r.stderr, r.stderr
        assert vehicle.received() is None


@pytest.fixture(scope="module")
def trained_policy(airpilot, tmp_path_factory):
    """A policy trained to the paper's budget (20,480 steps, seed 1: about 1 s of CPU) in the
    default task (40 s episodes) with the rich observation (12 values). `eval` flies it to
    (5, 5, 1.5) and it settles there after 10.04 s. Every budget tried from one rollout (2,048
    steps) to 40,960 settles there; 100-step episodes cannot hold the 12 s leg."""
    out = tmp_path_factory.mktemp("fly_policy") / "train"
    t = run(airpilot, "train", "--timesteps", "20480", "--seed", "1", "--set",
            "train.eval_episodes=1", "--set", "task.observation=rich", "--out", out, timeout=300)
    assert t.returncode == 0, t.stderr
    return out / "final.ckpt"


def test_fly_refuses_a_policy_of_another_task_before_sending(airpilot, trained_policy):
    with Listener() as vehicle:
        r = run(airpilot, "fly", "--link", vehicle.url, "--controller", "airpilot",
                "--checkpoint", trained_policy, "--set", "task.observation=paper", "--target",
                "5,5,1.5")
        assert r.returncode == 2, r.stderr
        assert "another env or task" in r.stderr, r.stderr
        assert vehicle.received() is None


def start(args, ready):
    """A process whose stderr line containing `ready` (returned) says it is up."""
    p = subprocess.Popen([str(a) for a in args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         stdin=subprocess.DEVNULL, text=True)
    for _ in range(50):
        line = (p.stderr if "sitl" in ready else p.stdout).readline()
        if ready in line:
            return p, line
    p.kill()
    raise AssertionError(f"{args[0]} did not say '{ready}'")


def stop(p):
    """SIGINT, then what it printed on stdout (its summary)."""
    if p.poll() is None:
        p.send_signal(signal.SIGINT)
    try:
        return p.communicate(timeout=30)[0]
    except subprocess.TimeoutExpired:
        p.kill()
        return p.communicate()[0]


def start_sitl(airpilot, *args):
    """`airpilot sitl --link udpin://127.0.0.1:0 ARGS` up: the process, its port and its home."""
    sitl, line = start([airpilot, "sitl", "--link", "udpin://127.0.0.1:0", *args],
                       "sitl: a PX4 quadrotor")
    port = int(line.split("udpin://127.0.0.1:")[1].split(",")[0])
    return sitl, port, line.split(", home ")[1].split(" ")[0]


def fly_against_sitl(airpilot, fly_args, sitl_args=("--lockstep",)):
    """`airpilot fly FLY_ARGS` against `airpilot sitl SITL_ARGS` over loopback UDP, the drone put
    at sitl's home (--sitl-reset --origin) and armed by fly: (fly's completed process, sitl's
    stdout). Generous timeouts: a loaded machine must not stop a flight."""
    sitl, port, home = start_sitl(airpilot, *sitl_args)
    try:
        return run(airpilot, "fly", "--link", f"udp://127.0.0.1:{port}", *fly_args, "--arm",
                   "--sitl-reset", "--origin", home, "--telemetry-timeout", "10",
                   timeout=300), stop(sitl)
    except BaseException:
        stop(sitl)
        raise


def policy_args(controller, policy):
    return ["--controller", controller] + (["--checkpoint", policy] if controller == "airpilot"
                                           else [])


@pytest.fixture(scope="module")
def lockstep_flight(airpilot, trained_policy):
    """CONTROLLER -> (fly's --json, sitl's --json) of its flight to (5, 5, 1.5) against `sitl
    --lockstep` (airpilot: the trained policy), flown once per module."""
    flights = {}

    def flight(controller):
        if controller not in flights:
            r, out = fly_against_sitl(
                airpilot, [*policy_args(controller, trained_policy), "--target", "5,5,1.5",
                           "--json"], ["--lockstep", "--json"])
            assert r.returncode == 0, r.stderr
            flights[controller] = json.loads(r.stdout), json.loads(out)
        return flights[controller]

    return flight


@pytest.mark.parametrize("controller", ["paper-pid", "airpilot"])
def test_fly_against_lockstep_sitl_flies_the_leg_eval_flies(airpilot, trained_policy,
                                                            lockstep_flight, controller):
    flown, _ = lockstep_flight(controller)
    e = run(airpilot, "eval", *policy_args(controller, trained_policy), "--target", "5,5,1.5",
            "--episodes", "1", "--json")
    assert e.returncode == 0, e.stderr
    evaluated = json.loads(e.stdout)
    assert flown["completed"] is True and flown["stopped"] == ""
    leg, ref = flown["per_leg"][0], evaluated["per_leg"][0]
    assert leg["settled"] and ref["settled"]  # both settle: the leg ends 50 steps after
    # The same step. fly decides it on the measured position, eval on the true one 2 ms later
    # (below): a leg whose sample at the edge of task.tolerance lies within 2 ms x its speed of
    # it settles one step apart. Here the nearest samples lie 3.2 mm from it at 2 ms x 0.2 m/s =
    # 0.4 mm (the policy), 0.16 mm at 0.05 mm (paper-pid); a different seed (20,480 steps, seed
    # 2) lay 0.04 mm from it and settled 40 ms later in fly.
    assert leg["settling_time_s"] == ref["settling_time_s"], "see docs/mavlink.md"
    assert leg["duration_s"] == ref["duration_s"]
    # The start is the reset's, the settle step the same: to the last bit.
    for key in ["distance_m", "effective_speed_mps"]:
        assert leg[key] == pytest.approx(ref[key], rel=1e-12), key
    # Position metrics: eval reads the true position, fly the measured one, taken 2 ms (one
    # physics step) earlier: they differ by about 2 ms x the speed (docs/mavlink.md).
    for key in ["nav_error_m", "final_error_m", "overshoot_m"]:
        assert leg[key] == pytest.approx(ref[key], abs=3e-3), (key, leg[key], ref[key])
    # The tilt from ATTITUDE at the agent rate, the env's over every physics step.
    assert leg["max_tilt_deg"] == pytest.approx(ref["max_tilt_deg"], abs=0.1)
    # The summary under eval's names.
    for key in ["success_rate", "effective_speed_mps", "settling_time_s"]:
        assert flown[key] == evaluated[key], key
    assert flown["nav_error_m"] == pytest.approx(evaluated["nav_error_m"], abs=3e-3)
    assert flown["energy_j"] is None  # not measured over MAVLink
    stats = flown["link_stats"]
    assert stats["crc_errors"] == 0 and stats["dropped"] == 0
    assert stats["control_steps"] == round(ref["duration_s"] * 25)
    assert stats["latency_ms_max"] >= stats["latency_ms_median"] >= 0


@pytest.mark.parametrize("controller", ["paper-pid", "airpilot"])
def test_fly_against_lockstep_mocap_sitl_judges_the_leg_as_eval(airpilot, trained_policy,
                                                              lockstep_flight, controller,
                                                              tmp_path):
    # `sitl --mocap` sends the true state as ODOMETRY (MOCAP) after every physics step; fly
    # judges the leg on it (the controller still on the telemetry): eval's metrics to float32.
    args = [*policy_args(controller, trained_policy), "--target", "5,5,1.5", "--json", "--out",
            tmp_path / "flight.h5"]
    r, _ = fly_against_sitl(airpilot, args, ["--lockstep", "--mocap", "--json"])
    assert r.returncode == 0, r.stderr
    flown = json.loads(r.stdout)
    e = run(airpilot, "eval", *policy_args(controller, trained_policy), "--target", "5,5,1.5",
            "--episodes", "1", "--json")
    assert e.returncode == 0, e.stderr
    leg, ref = flown["per_leg"][0], json.loads(e.stdout)["per_leg"][0]
    assert flown["completed"] is True and flown["metrics_source"] == "mocap", flown
    steps = round(ref["duration_s"] * 25)
    assert flown["mocap_samples"] == steps + 1  # the leg's start and every control step
    assert flown["link_stats"]["mocap"] >= steps * 20  # one per physics step (2 ms)
    # The controller flew on the same telemetry as without --mocap: the same flight.
    telemetry, _ = lockstep_flight(controller)
    assert leg["settling_time_s"] == telemetry["per_leg"][0]["settling_time_s"]
    assert leg["settled"] and ref["settled"]
    assert leg["settling_time_s"] == ref["settling_time_s"]
    assert leg["duration_s"] == ref["duration_s"]
    for key in ["distance_m", "effective_speed_mps"]:
        assert leg[key] == pytest.approx(ref[key], rel=1e-12), key
    # The wire's float32 NED position from home (|x| < 8 m: half an ulp <= 4.8e-7 m per axis):
    # a distance to the target within 1e-6 m of eval's double one.
    for key in ["nav_error_m", "final_error_m", "overshoot_m"]:
        assert leg[key] == pytest.approx(ref[key], rel=0, abs=1e-6), (key, leg[key], ref[key])
    # The largest tilt of the period's physics steps, as the env takes it, from the float32
    # quaternion (each component to 6e-8 relative): relative 1e-6.
    assert leg["max_tilt_deg"] == pytest.approx(ref["max_tilt_deg"], rel=1e-6, abs=1e-9)
    # --out records the source, and its trajectory is the truth's: one sample per judged step.
    h5py = pytest.importorskip("h5py")
    with h5py.File(tmp_path / "flight.h5", "r") as f:
        (g,) = f["runs"].values()
        assert g["flight"].attrs["metrics_source"] == "mocap"
        assert g["flight"].attrs["mocap_samples"] == steps + 1
        assert g["trajectories/leg_0"].attrs["samples"] == steps + 1


def test_fly_against_real_time_sitl_settles_as_fast_as_against_lockstep(airpilot, trained_policy,
                                                                        lockstep_flight):
    # Issue 25 §4: the trained policy flown against `sitl --speed 1` settles, its EffectiveSpeed
    # within 10 % of its lockstep flight. In real time the setpoints meet the physics steps
    # wherever the wall clock puts them, so the legs differ a little; lockstep is exact. About
    # 15 s of wall time: 1.2 s of setpoints before OFFBOARD, the 12.2 s leg, the hold.
    lock, lock_sitl = lockstep_flight("airpilot")
    r, out = fly_against_sitl(airpilot, [*policy_args("airpilot", trained_policy), "--target",
                                         "5,5,1.5", "--json"], ["--speed", "1", "--json"])
    assert r.returncode == 0, r.stderr
    real, real_sitl = json.loads(r.stdout), json.loads(out)
    a, b = lock["per_leg"][0], real["per_leg"][0]
    assert a["settled"] and b["settled"], (a, b)
    assert b["effective_speed_mps"] == pytest.approx(a["effective_speed_mps"], rel=0.10), (a, b)
    assert b["distance_m"] == pytest.approx(a["distance_m"], abs=0.05)
    # Real time was paced: the vehicle's clock went no faster than the wall's (a generous
    # bound the other way: a loaded machine may fall behind).
    assert real_sitl["sim_time_s"] <= real_sitl["wall_time_s"] * 1.02 + 0.05
    # It heard fly's setpoints about every agent period (40 ms; fly streams at 50 Hz before
    # the leg), and lockstep none at a wall-clock pace.
    assert 15 <= real_sitl["setpoint_interval_ms_median"] <= 45, real_sitl
    assert real_sitl["setpoints_received"] > 150 and lock_sitl["setpoints_received"] > 150


class PtyPair:
    """Two ptys whose masters a thread joins: the slaves are the two ends of a serial cable."""

    def __enter__(self):
        self.masters, slaves = zip(os.openpty(), os.openpty())
        self.slaves = slaves
        for fd in slaves:
            tty.setraw(fd)
        self.names = [os.ttyname(fd) for fd in slaves]
        self.done = threading.Event()
        self.thread = threading.Thread(target=self.relay, daemon=True)
        self.thread.start()
        return self

    def relay(self):
        a, b = self.masters
        while not self.done.is_set():
            ready, _, _ = select.select([a, b], [], [], 0.05)
            for fd in ready:
                try:
                    os.write(b if fd == a else a, os.read(fd, 4096))
                except OSError:
                    pass

    def __exit__(self, *exc):
        self.done.set()
        self.thread.join()
        for fd in (*self.masters, *self.slaves):
            os.close(fd)


def test_fly_against_lockstep_sitl_over_a_serial_pty_pair(airpilot):
    with PtyPair() as pty:
        sitl, line = start([airpilot, "sitl", "--link", f"serial://{pty.names[0]}:921600",
                            "--lockstep"], "sitl: a PX4 quadrotor")
        try:
            home = line.split(", home ")[1].split(" ")[0]
            r = run(airpilot, "fly", "--link", f"serial://{pty.names[1]}:921600", "--controller",
                    "fixed-pid", "--target", "5,5,1.5", "--arm", "--sitl-reset", "--origin",
                    home, "--telemetry-timeout", "10", "--json")
        finally:
            stop(sitl)
    assert r.returncode == 0, r.stderr
    leg = json.loads(r.stdout)["per_leg"][0]
    e = run(airpilot, "eval", "--controller", "fixed-pid", "--target", "5,5,1.5", "--episodes",
            "1", "--json")
    ref = json.loads(e.stdout)["per_leg"][0]
    assert leg["settled"] and leg["settling_time_s"] == ref["settling_time_s"]
    assert leg["effective_speed_mps"] == pytest.approx(ref["effective_speed_mps"], rel=1e-12)


def test_fly_stops_and_holds_when_the_drone_leaves_the_arena(airpilot, tmp_path):
    # paper-pid overshoots (5, 5, 1.5) by 2.3 m along the diagonal: past an arena edge at 6.5 m.
    r, out = fly_against_sitl(airpilot, ["--controller", "paper-pid", "--target", "5,5,1.5",
                                         "--set", "task.arena_max=[6.5, 6.5, 6]", "--json",
                                         "--out", tmp_path / "flight.h5"])
    assert r.returncode == 1, r.stderr
    report = json.loads(r.stdout)
    assert report["stopped"].startswith("the vehicle left the arena (task.arena_min/max) at (6.")
    assert not report["per_leg"][0]["settled"] and report["link_stats"]["control_steps"] > 25
    assert "DO_SET_MODE AUTO.LOITER: ACCEPTED" in r.stderr
    assert "armed AUTO.LOITER" in out  # sitl's summary: the vehicle holds
    # The safety stop still writes the flight flown, marked with how it ended.
    h5py = pytest.importorskip("h5py")
    with h5py.File(tmp_path / "flight.h5", "r") as f:
        (g,) = f["runs"].values()
        assert g["flight"].attrs["status"] == "stopped"
        assert g["flight"].attrs["stopped"] == report["stopped"]
        n = g["trajectories/leg_0"].attrs["samples"]
        assert n == report["link_stats"]["control_steps"] + 1
        assert max(g["trajectories/leg_0/position"][n - 1, :2]) > 6.5  # the sample outside
        assert g["evaluation/legs"].attrs["rows"] == 1
        assert g["evaluation/legs/settled"][0] == 0


def fly_at(airpilot, codec_tool, faults, *args):
    vehicle, line = start([codec_tool, "vehicle", *faults], "port ")
    try:
        port = int(line.split()[1])
        return run(airpilot, "fly", "--link", f"udp://127.0.0.1:{port}", "--controller",
                   "paper-pid", "--target", "5,5,1.5", "--json", *args)
    finally:
        vehicle.kill()
        vehicle.wait()


def test_fly_stops_when_the_vehicle_refuses_offboard(airpilot, codec_tool):
    r = fly_at(airpilot, codec_tool, ["refuse-offboard"], "--arm")
    assert r.returncode == 1, r.stderr
    report = json.loads(r.stdout)
    assert report["completed"] is False
    assert report["stopped"].startswith("DO_SET_MODE OFFBOARD refused: COMMAND_ACK DENIED")
    assert report["per_leg"] == []
    assert "DO_SET_MODE AUTO.LOITER: ACCEPTED" in r.stderr  # then it asked for the hold


def test_fly_stops_when_the_heartbeat_stops(airpilot, codec_tool):
    r = fly_at(airpilot, codec_tool, ["heartbeats-for=4"], "--arm", "--link-timeout", "1.5")
    assert r.returncode == 1, r.stderr
    assert "no HEARTBEAT from the vehicle for 1.5" in json.loads(r.stdout)["stopped"], r.stdout


def test_fly_stops_and_holds_when_the_telemetry_stalls(airpilot, codec_tool):
    r = fly_at(airpilot, codec_tool, ["telemetry-for=5"], "--arm")
    assert r.returncode == 1, r.stderr
    report = json.loads(r.stdout)
    assert report["stopped"].startswith("telemetry stalled: no "), report["stopped"]
    assert len(report["per_leg"]) == 1 and not report["per_leg"][0]["settled"]
    assert report["link_stats"]["control_steps"] > 0  # the controller had flown
    assert "DO_SET_MODE AUTO.LOITER: ACCEPTED" in r.stderr


def test_fly_refuses_a_vehicle_outside_the_arena(airpilot, codec_tool):
    r = fly_at(airpilot, codec_tool, [], "--arm", "--origin", "100,0,0")
    assert r.returncode == 1, r.stderr
    report = json.loads(r.stdout)
    assert "outside the arena" in report["stopped"] and "(100.000, 0.000, 1.000)" in report[
        "stopped"]
    assert report["link_stats"]["commands_sent"] == 2  # the two intervals, no mode asked for


def interrupted(args, said, after=0.0):
    """`args` started, SIGINT `after` s once it said `said` on stderr: (its exit code, stderr)."""
    p = subprocess.Popen([str(a) for a in args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         stdin=subprocess.DEVNULL, text=True)
    err = ""
    for _ in range(50):
        err += p.stderr.readline()
        if said in err:
            break
    time.sleep(after)
    p.send_signal(signal.SIGINT)
    err += p.communicate(timeout=TIMEOUT)[1]
    return p.returncode, err


def test_fly_asks_for_the_hold_on_sigint(airpilot, codec_tool):
    vehicle, line = start([codec_tool, "vehicle"], "port ")
    try:
        port = int(line.split()[1])
        # Without --arm it waits for a pilot.
        code, err = interrupted([airpilot, "fly", "--link", f"udp://127.0.0.1:{port}",
                                 "--controller", "paper-pid", "--target", "5,5,1.5", "--land"],
                                "waiting for a pilot to arm")
    finally:
        vehicle.kill()
        vehicle.wait()
    assert code == 1, err
    assert "interrupted (SIGINT)" in err and "DO_SET_MODE AUTO.LAND: ACCEPTED" in err, err


SCENE = "models/scenes/pillars_boxes.xml"


def in_scene(scene, pace="--lockstep"):
    """sitl's arguments for `scene` (its obstacles)."""
    return [*pace.split(), "--set", f'model.path="{scene}"']


@pytest.fixture(scope="module")
def mission_flight(airpilot, tmp_path_factory):
    """paper-pid's mission through pillars_boxes flown over MAVLink (--out), and `airpilot
    mission` of the same controller and scene (--out)."""
    folder = tmp_path_factory.mktemp("fly_mission")
    r, _ = fly_against_sitl(airpilot, ["--controller", "paper-pid", "--mission", SCENE, "--json",
                                       "--out", folder / "flight.h5"], in_scene(SCENE))
    assert r.returncode == 0, r.stderr
    m = run(airpilot, "mission", "--scene", SCENE, "--controller", "paper-pid", "--json", "--out",
            folder / "mission.h5")
    assert m.returncode == 0, m.stderr
    return json.loads(r.stdout), json.loads(m.stdout), folder


def test_fly_mission_against_lockstep_sitl_flies_the_waypoints_mission_flies(mission_flight):
    flown, simulated, _ = mission_flight
    assert flown["completed"] is True
    fm = flown["mission"]
    # The same plan, the same waypoints sent at the same steps, the same end.
    for key in ["start", "goal", "length_m", "waypoints", "setpoints_sent", "samples",
                "reached_goal"]:
        assert fm[key] == simulated[key], key
    assert fm["reached_goal"] is True and fm["setpoints_sent"] == fm["waypoints"] - 2
    assert fm["time_s"] == pytest.approx(simulated["time_s"], abs=1e-9)
    legs, ref = flown["per_leg"], simulated["per_leg"]
    assert len(legs) == len(ref) == fm["waypoints"] - 1
    for leg, r in zip(legs, ref):
        assert leg["target"] == r["target"]
        assert leg["duration_s"] == r["duration_s"] and leg["settled"] == r["settled"]
        assert leg["settling_time_s"] == r["settling_time_s"]
        # Each leg starts where the drone is: the env's true position, fly's measured one (one
        # physics step, 2 ms, earlier): they differ by 2 ms x the speed (docs/mavlink.md).
        for key in ["distance_m", "nav_error_m", "final_error_m", "overshoot_m"]:
            assert leg[key] == pytest.approx(r[key], abs=3e-3), key
        assert leg["start"] == pytest.approx(r["start"], abs=3e-3)
    stats = flown["link_stats"]
    assert stats["control_steps"] == fm["samples"] - 1
    assert stats["dropped"] == 0 and set(stats["dropped_by_reason"]) >= {"bad_crc", "garbage"}


def test_fly_mission_with_timed_setpoints_sends_them_at_the_steps_mission_does(airpilot):
    scene, timed = "models/scenes/narrow_gap.xml", ["--set", "mission.setpoints=timed"]
    r, _ = fly_against_sitl(airpilot, ["--controller", "px4-default", "--mission", scene, "--json",
                                       *timed], in_scene(scene))
    assert r.returncode == 0, r.stderr
    m = run(airpilot, "mission", "--scene", scene, "--controller", "px4-default", "--json", *timed)
    flown, simulated = json.loads(r.stdout), json.loads(m.stdout)
    # Waypoint k at k s: on the vehicle's clock and on the simulation's, the same step.
    for key in ["samples", "setpoints_sent", "reached_goal"]:
        assert flown["mission"][key] == simulated[key], key
    assert [leg["duration_s"] for leg in flown["per_leg"]] == [
        leg["duration_s"] for leg in simulated["per_leg"]]


def test_the_flight_file_renders_and_reports_beside_the_simulated_mission(airpilot,
                                                                          mission_flight):
    flown, _, folder = mission_flight
    h5py = pytest.importorskip("h5py")
    with h5py.File(folder / "flight.h5", "r") as f:
        (run_id,) = list(f["runs"])
        g = f["runs"][run_id]
        assert g.attrs["status"] == "complete" and g["flight"].attrs["status"] == "completed"
        n = flown["mission"]["samples"]
        assert g["trajectories/leg_0/position"].shape == (n, 3)
        assert g["trajectories/leg_0/setpoint"].shape == (n, 4)
        assert g["trajectories/leg_0/planned_path"].shape[0] >= 2
        assert g["evaluation/legs"].attrs["rows"] == len(flown["per_leg"])
        assert g["flight"].attrs["control_steps"] == n - 1
        assert g["flight/waypoints"].shape == (flown["mission"]["waypoints"], 3)
        assert "[mission]" in g["config_toml"][()].decode()
    video = folder / "flight.mp4"
    r = run(airpilot, "render", folder / "flight.h5", "--run", "controller=paper-pid", "--out",
            video, "--set", "render.width=320", "--set", "render.height=240", "--set",
            "render.end_time=1")
    assert r.returncode == 0, r.stderr
    probe = run("ffprobe", "-v", "error", "-select_streams", "v:0", "-show_entries",
                "stream=codec_name,nb_frames", "-of", "csv=p=0", video)
    codec, frames = probe.stdout.strip().split(",")
    assert codec == "h264" and int(frames) > 10
    r = run(airpilot, "report", folder / "mission.h5", folder / "flight.h5", "--json")
    assert r.returncode == 0, r.stderr
    report = json.loads(r.stdout)
    groups = {g["keys"]["source"]: g for g in report["groups"]}
    assert set(groups) == {"", '"mavlink"'}, groups  # the simulation and the flight apart
    speed = {k: g["metrics"]["effective_speed_mps"] for k, g in groups.items()}
    assert speed['"mavlink"']["mean"] == pytest.approx(flown["effective_speed_mps"])
    assert speed[""]["mean"] == pytest.approx(speed['"mavlink"']["mean"], abs=1e-3)


def test_ctrl_c_mid_mission_leaves_a_complete_file_of_the_flown_part(airpilot, tmp_path):
    out = tmp_path / "flight.h5"
    sitl, port, home = start_sitl(airpilot, *in_scene(SCENE, "--speed 1"))  # 37 s to fly it all
    try:
        # 1 s in: some of the mission's 920 steps flown, far from all.
        code, err = interrupted([airpilot, "fly", "--link", f"udp://127.0.0.1:{port}",
                                 "--controller", "paper-pid", "--mission", SCENE, "--arm",
                                 "--sitl-reset", "--origin", home, "--telemetry-timeout", "10",
                                 "--out", out], "mission of 32 waypoints", after=1.0)
    finally:
        stop(sitl)
    assert code == 1, err
    assert "interrupted (SIGINT)" in err and "DO_SET_MODE AUTO.LOITER: ACCEPTED" in err, err
    assert [p.name for p in tmp_path.iterdir()] == ["flight.h5"]  # no temporary left
    h5py = pytest.importorskip("h5py")
    with h5py.File(out, "r") as f:
        (g,) = f["runs"].values()
        assert g["flight"].attrs["status"] == "stopped"
        assert g["flight"].attrs["stopped"].startswith("interrupted (SIGINT)")
        n = g["trajectories/leg_0"].attrs["samples"]
        assert 1 <= n < 921  # the flown part, not the whole mission
        assert g["trajectories/leg_0/position"].shape == (n, 3)
        assert g["trajectories/leg_0/setpoint"].shape == (n, 4)
        # The last setpoint sent may still wait for its telemetry.
        assert g["flight"].attrs["control_steps"] in (n - 1, n)
        assert g["evaluation/legs"].attrs["rows"] >= 1  # the leg flown when it stopped
    r = run(airpilot, "report", out, "--json")
    assert r.returncode == 0, r.stderr


@pytest.mark.parametrize("args, flag, why", [
    (["--mission", SCENE, "--target", "5,5,1.5"], "--target and --mission", "give one"),
    (["--mission", "models/scenes/no_such_scene.xml"], "--mission models/scenes/no_such",
     "no such file"),
    (["--mission", "models/scenes/narrow_gap.xml", "--start", "2,5,1"], "--start (mission.start)",
     "inside obstacle 'obstacle_wall_left'"),
    (["--mission", "models/scenes/narrow_gap.xml", "--goal", "50,5,1"], "--goal (mission.goal)",
     "outside the room"),
    (["--mission", "models/scenes/narrow_gap.xml", "--start", "1,1,1", "--goal", "9,9,1.5",
      "--set", "planner.safety_margin=0.25"], "--mission models/scenes/narrow_gap.xml",
     "no collision-free path"),
    (["--target", "5,5,1.5", "--start", "1,1,1"], "--start and --goal go with --mission", ""),
])
def test_fly_refuses_a_bad_mission_before_sending(airpilot, tmp_path, args, flag, why):
    with Listener() as vehicle:
        r = run(airpilot, "fly", "--link", vehicle.url, "--controller", "paper-pid", *args,
                "--out", tmp_path / "flight.h5")
        assert r.returncode == 2, r.stderr
        assert flag in r.stderr and why in r.stderr, r.stderr
        assert vehicle.received() is None
    assert list(tmp_path.iterdir()) == []


def test_fly_refuses_an_out_it_cannot_write_before_sending(airpilot, tmp_path):
    taken = tmp_path / "taken.h5"
    taken.write_bytes(b"a flight of before")
    with Listener() as vehicle:
        for out, why in [(taken, "exists (nothing was overwritten)"),
                         (tmp_path / "no_folder" / "f.h5", "no such folder")]:
            r = run(airpilot, "fly", "--link", vehicle.url, "--controller", "paper-pid",
                    "--target", "5,5,1.5", "--out", out)
            assert r.returncode == 2 and f"--out {out}" in r.stderr and why in r.stderr, r.stderr
        assert vehicle.received() is None
    assert taken.read_bytes() == b"a flight of before"
