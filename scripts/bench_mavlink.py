#!/usr/bin/env python3
"""Issue 25 §5's measurements of the MAVLink side (docs/performance.md, "MAVLink"):

(a) the bridge: `airpilot fly` flying paper-pid for 60 s against `airpilot sitl --speed 1` over
    loopback UDP: its latency from a LOCAL_POSITION_NED received to its setpoint sent (median,
    p99, max: fly --json's link_stats), and the setpoints' jitter as the vehicle receives them
    (|interval - 40 ms|: median, p99, max: sitl --json). fly streams at 25 Hz (--rate 25), the
    agent rate, so every interval's nominal value is the agent period.
(b) sitl's real-time factor on one core with a client flying it: `sitl --lockstep` and `fly`
    (paper-pid, one leg to 5,5,1.5), both under `taskset -c CORE`: simulated s per wall s of the
    whole session (fly's fixed waits in wall time included) and per CPU s of both processes
    (what one core gives when nobody waits); then `sitl --speed 20` flown the same way (does it
    keep 20x with a client?), and `sitl --speed 1e6` alone for 60 simulated s (its ceiling).

Run from the checkout after building: `/usr/bin/python3 scripts/bench_mavlink.py [--bin
build/bin/airpilot] [--core 0] [--seconds 60]`. It prints the figures as JSON lines on stderr and
a markdown table for docs/performance.md on stdout. A script, not an `airpilot bench` mode:
it measures two processes talking over a socket as a user runs them, pinned with taskset, which
an in-process benchmark of the env cannot show. Exit 0, or 1 naming what failed.
"""
import argparse
import datetime
import json
import os
import resource
import signal
import subprocess
import sys


def cpu_of_children():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


class Sitl:
    """`airpilot sitl ARGS --json` on a free udpin port until stop(); its summary."""

    def __init__(self, prefix, airpilot, *args):
        self.p = subprocess.Popen([*prefix, airpilot, "sitl", "--link", "udpin://127.0.0.1:0",
                                   "--json", *args], stdout=subprocess.PIPE,
                                  stderr=subprocess.PIPE, stdin=subprocess.DEVNULL, text=True)
        line = self.p.stderr.readline()
        if "udpin://127.0.0.1:" not in line:
            self.p.kill()
            sys.exit(f"bench_mavlink: sitl did not start: {line}{self.p.stderr.read()}")
        self.port = int(line.split("udpin://127.0.0.1:")[1].split(",")[0])
        self.home = line.split(", home ")[1].split(" ")[0]

    def stop(self):
        if self.p.poll() is None:
            self.p.send_signal(signal.SIGINT)
        out, err = self.p.communicate(timeout=60)
        if self.p.returncode != 0:
            sys.exit(f"bench_mavlink: sitl exited {self.p.returncode}: {err}")
        return json.loads(out)


def fly(prefix, airpilot, sitl, *args):
    r = subprocess.run([*prefix, airpilot, "fly", "--link", f"udp://127.0.0.1:{sitl.port}",
                        "--controller", "paper-pid", "--target", "5,5,1.5", "--arm",
                        "--sitl-reset", "--origin", sitl.home, "--telemetry-timeout", "10",
                        "--json", *args], capture_output=True, text=True, timeout=900,
                       stdin=subprocess.DEVNULL)
    if r.returncode != 0:
        sitl.stop()
        sys.exit(f"bench_mavlink: fly exited {r.returncode}: {r.stderr}")
    return json.loads(r.stdout)


def session(prefix, airpilot, sitl_args, fly_args=()):
    """sitl + fly, both under prefix: (fly's json, sitl's json, CPU s of both)."""
    c0 = cpu_of_children()
    sitl = Sitl(prefix, airpilot, *sitl_args)
    flown = fly(prefix, airpilot, sitl, *fly_args)
    summary = sitl.stop()
    return flown, summary, cpu_of_children() - c0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--bin", default="build/bin/airpilot")
    ap.add_argument("--core", type=int, default=0, help="the core of (b) (taskset -c)")
    ap.add_argument("--seconds", type=float, default=60, help="(a)'s flight [s]")
    o = ap.parse_args()
    airpilot = os.path.abspath(o.bin)
    pin = ["taskset", "-c", str(o.core)]

    # (a) A leg that cannot settle flies for exactly --seconds: a settle needs all but the
    # first of its steps at the target, 7 m from the start.
    steps = int(round(o.seconds * 25))
    flown, summary, _ = session([], airpilot, ["--speed", "1"],
                                ["--rate", "25", "--set", f"task.episode_steps={steps}",
                                 "--set", f"task.settle_steps={steps - 1}"])
    link = flown["link_stats"]
    a = {k: link[k] for k in ["control_steps", "latency_ms_median", "latency_ms_p99",
                              "latency_ms_max"]}
    a.update({k: summary[k] for k in summary if k.startswith("setpoint")})
    a["leg_duration_s"] = flown["per_leg"][0]["duration_s"]
    print(json.dumps({"bridge": a}), file=sys.stderr)

    # (b) Real-time factor on one core.
    b = {}
    flown, summary, cpu = session(pin, airpilot, ["--lockstep"])
    b["lockstep"] = {"sim_s": summary["sim_time_s"], "wall_s": summary["wall_time_s"],
                     "cpu_s_both": cpu, "cpu_s_sitl": summary["cpu_time_s"],
                     "settled": flown["per_leg"][0]["settled"],
                     "effective_speed_mps": flown["per_leg"][0]["effective_speed_mps"]}
    flown, summary, cpu = session(pin, airpilot, ["--speed", "20"])
    b["speed20"] = {"sim_s": summary["sim_time_s"], "wall_s": summary["wall_time_s"],
                    "cpu_s_both": cpu, "settled": flown["per_leg"][0]["settled"],
                    "effective_speed_mps": flown["per_leg"][0]["effective_speed_mps"]}
    r = subprocess.run([*pin, airpilot, "sitl", "--link", "udpin://127.0.0.1:0", "--speed", "1e6",
                        "--duration", "60", "--json"], capture_output=True, text=True,
                       timeout=600, stdin=subprocess.DEVNULL)
    if r.returncode != 0:
        sys.exit(f"bench_mavlink: sitl --speed 1e6 exited {r.returncode}: {r.stderr}")
    alone = json.loads(r.stdout)
    b["alone"] = {"sim_s": alone["sim_time_s"], "wall_s": alone["wall_time_s"]}
    print(json.dumps({"real_time_factor": b}), file=sys.stderr)

    lock, s20, al = b["lockstep"], b["speed20"], b["alone"]
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True).stdout.strip() or "?"
    load = os.getloadavg()[0]
    print(f"Measured {datetime.date.today()} at {commit} by `/usr/bin/python3 "
          f"scripts/bench_mavlink.py` ({os.cpu_count()} cores, load average {load:.1f} "
          "at the end).\n")
    print("| measurement | median | p99 | max | target |")
    print("|---|---|---|---|---|")
    print(f"| fly: LOCAL_POSITION_NED received -> setpoint sent, {a['control_steps']} control "
          f"steps over {a['leg_duration_s']:.0f} s real time | {a['latency_ms_median']:.3f} ms | "
          f"{a['latency_ms_p99']:.3f} ms | {a['latency_ms_max']:.3f} ms | p99 < 1 ms |")
    print(f"| sitl: setpoint arrival, deviation from {a['setpoint_period_ms']:.0f} ms, "
          f"{a['setpoints_received']} setpoints | {a['setpoint_jitter_ms_median']:.3f} ms | "
          f"{a['setpoint_jitter_ms_p99']:.3f} ms | {a['setpoint_jitter_ms_max']:.3f} ms | |")
    print()
    print(f"| sitl on one core (taskset -c {o.core}) | simulated s | wall s | real-time factor "
          "| target |")
    print("|---|---|---|---|---|")
    print(f"| `--lockstep` + fly (paper-pid leg, settled: {lock['settled']}), per wall s | "
          f"{lock['sim_s']:.2f} | {lock['wall_s']:.2f} | {lock['sim_s'] / lock['wall_s']:.1f}x "
          "| none (fly's 1.2 s of setpoint stream before OFFBOARD is wall time) |")
    print(f"| the same, per CPU s of sitl + fly ({lock['cpu_s_both']:.3f} s; sitl alone "
          f"{lock['cpu_s_sitl']:.3f} s) | {lock['sim_s']:.2f} | | "
          f"{lock['sim_s'] / lock['cpu_s_both']:.0f}x | >= 20x |")
    print(f"| `--speed 20` + fly (settled: {s20['settled']}, EffectiveSpeed "
          f"{s20['effective_speed_mps']:.4f} m/s; lockstep {lock['effective_speed_mps']:.4f}) | "
          f"{s20['sim_s']:.2f} | {s20['wall_s']:.2f} | {s20['sim_s'] / s20['wall_s']:.1f}x | "
          ">= 20x |")
    print(f"| `--speed 1e6 --duration 60`, no client | {al['sim_s']:.2f} | {al['wall_s']:.2f} | "
          f"{al['sim_s'] / al['wall_s']:.0f}x | |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
