"""`airpilot sitl` (experiments/cli/sitl_command.cc): bad links and numbers are bad input (exit 2,
naming them), a run for --duration simulated seconds ends with its summary. The protocol is
tested by tests/mavlink/ and, against this command, by ctest's mavlink_node_sitl; `airpilot fly`
against it (lockstep and `--speed 1`) by test_fly_command.py."""
import json
import socket
import subprocess


def sitl(airpilot, *args):
    return subprocess.run([airpilot, "sitl", *args], capture_output=True, text=True, timeout=60,
                          stdin=subprocess.DEVNULL)


def test_sitl_refuses_a_bad_link_naming_it(airpilot):
    for url, why in [("tcp://127.0.0.1:5760", "unknown scheme 'tcp'"),
                     ("udp://127.0.0.1:0", "bad port '0'"),
                     ("serial:///dev/ttyS0:12345", "bad baud '12345'"),
                     ("serial:///dev/airpilot-no-such-tty:57600", "cannot open")]:
        r = sitl(airpilot, "--link", url, "--duration", "1")
        assert r.returncode == 2, (url, r.stderr)
        assert url in r.stderr and why in r.stderr and "--link" in r.stderr, r.stderr
        assert r.stdout == ""


def test_sitl_refuses_a_bad_gcs_link_naming_it(airpilot):
    for url, why in [("tcp://127.0.0.1:14550", "unknown scheme 'tcp'"),
                     ("udp://127.0.0.1:0", "bad port '0'")]:
        r = sitl(airpilot, "--link", "udpin://127.0.0.1:0", "--gcs", url, "--duration", "1")
        assert r.returncode == 2, (url, r.stderr)
        assert url in r.stderr and why in r.stderr and "--gcs" in r.stderr, r.stderr
        assert r.stdout == ""


def test_sitl_refuses_a_port_in_use(airpilot):
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        url = f"udpin://127.0.0.1:{s.getsockname()[1]}"
        r = sitl(airpilot, "--link", url, "--duration", "1")
    assert r.returncode == 2 and url in r.stderr and "cannot listen" in r.stderr, r.stderr


def test_sitl_refuses_bad_numbers(airpilot):
    for args, name in [(["--speed", "0"], "--speed"), (["--speed", "nan"], "--speed"),
                       (["--duration", "-1"], "--duration"),
                       (["--set", "task.agent_rate_hz=7"], "agent_rate_hz")]:
        r = sitl(airpilot, "--link", "udpin://127.0.0.1:0", *args)
        assert r.returncode == 2 and name in r.stderr, (args, r.stderr)


def test_sitl_runs_for_its_duration_and_summarises_it(airpilot):
    r = sitl(airpilot, "--link", "udpin://127.0.0.1:0", "--duration", "2", "--speed", "20",
             "--json")
    assert r.returncode == 0, r.stderr
    summary = json.loads(r.stdout)
    assert abs(summary["sim_time_s"] - 2.0) < 1e-6
    assert summary["steps"] == 50  # 25 Hz
    # 20 x real time: paced (it waited for the wall clock), and far from real time (a generous
    # bound: 0.1 s expected).
    assert 0.09 <= summary["wall_time_s"] < 2.0
    assert summary["armed"] is False and summary["mode"] == "AUTO.LOITER"
    assert summary["frames_sent"] == 0  # nobody spoke: a udpin link has no partner to send to
    assert "a PX4 quadrotor (sysid 1) on udpin://127.0.0.1:" in r.stderr


# SET_POSITION_TARGET_LOCAL_NED from 255/190 to 1/1, velocity (1, 0, -0.5) NED, yaw pi/2: the
# reference's packet, whose bytes node-mavlink produces too (tests/mavlink/codec_test.cc).
SETPOINT = bytes.fromhex(
    "fd35000001ffbe540000e80300000000000000000000000000000000803f00000000000000bf000000000000"
    "000000000000db0fc93f00000000c7090101019200")


def test_sitl_lockstep_advances_one_agent_period_per_setpoint(airpilot):
    p = subprocess.Popen([airpilot, "sitl", "--link", "udpin://127.0.0.1:0", "--lockstep",
                          "--duration", "0.4", "--json"], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, stdin=subprocess.DEVNULL, text=True)
    try:
        line = p.stderr.readline()
        port = int(line.rsplit(":", 1)[1].split(",")[0])
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            s.settimeout(10)
            s.sendto(SETPOINT, ("127.0.0.1", port))
            s.recvfrom(4096)  # the vehicle answers (streams of the step): one period per setpoint
            for _ in range(7):
                s.sendto(SETPOINT, ("127.0.0.1", port))
            # Without setpoints nothing advances: 9 of the 10 periods of 0.4 s are flown (the
            # first at the start, to send the first heartbeat).
            try:
                p.wait(timeout=0.5)
            except subprocess.TimeoutExpired:
                pass
            assert p.poll() is None, "lockstep advanced without setpoints"
            s.sendto(SETPOINT, ("127.0.0.1", port))
            out, err = p.communicate(timeout=30)
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    assert p.returncode == 0, err
    summary = json.loads(out)
    assert summary["steps"] == 10 and abs(summary["sim_time_s"] - 0.4) < 1e-9
    assert summary["packets_received"] == 9 and summary["packets_dropped"] == 0


# HEARTBEAT (the reference's packet: 1/1, a PX4 quadrotor in OFFBOARD).
HEARTBEAT = bytes.fromhex("fd09000000010100000000000600020c810403d291")


def test_sitl_lockstep_answers_a_heartbeat_at_once_and_names_its_home(airpilot):
    p = subprocess.Popen([airpilot, "sitl", "--link", "udpin://127.0.0.1:0", "--lockstep"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, stdin=subprocess.DEVNULL,
                         text=True)
    try:
        line = p.stderr.readline()
        port = int(line.rsplit(":", 1)[1].split(",")[0])
        home = [float(v) for v in line.split(", home ")[1].split(" ")[0].split(",")]
        assert home[:2] == [0.0, 0.0] and 0 < home[2] < 0.5, line  # under task.start, on the floor
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            s.settimeout(10)
            s.sendto(HEARTBEAT, ("127.0.0.1", port))
            reply = s.recvfrom(4096)[0]  # no setpoint sent: time stands still, yet it answers
            assert reply[0] == 0xFD and reply[7:10] == b"\x00\x00\x00", reply.hex()
    finally:
        p.send_signal(2)
        out, _ = p.communicate(timeout=30)
    assert p.returncode == 0 and "; 1 packets in (0 dropped)" in out, out
