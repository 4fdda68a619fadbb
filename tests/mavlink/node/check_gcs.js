// A ground station written with node-mavlink, as QGroundControl sits beside PX4 SITL on 14550,
// on `airpilot sitl --gcs` while `airpilot fly` flies the drone on the first link (at 2 x real
// time; rates are counted on the vehicle's clock, time_boot_ms, so a loaded machine does not
// change them; lockstep would flood a receiver with a whole flight's messages in a second or two):
//   the GCS link's HEARTBEAT is a PX4 quadrotor and shows OFFBOARD once fly asked for it;
//   the GCS arms the vehicle (fly waits for a pilot to arm): the ACK comes back on the GCS link,
//   and fly flies;
//   the GCS link carries PX4 SITL's GCS rates (HEARTBEAT 1 Hz, ATTITUDE and LOCAL_POSITION_NED
//   50 Hz), and SET_MESSAGE_INTERVAL on it changes its own stream only (fly's 50 Hz goes on);
//   LOCAL_POSITION_NED on the GCS link shows the drone flying to the target.
// Usage: node check_gcs.js PATH/TO/airpilot. Exit 0, or 1 naming what failed.
'use strict';

const fs = require('fs');
const dgram = require('dgram');
const { spawn } = require('child_process');
const { requireNodeMavlink, groundStation, sleep } = require('./ground_station');

const { minimal, common } = requireNodeMavlink('check_gcs');

const airpilot = process.argv[2];
if (!airpilot || !fs.existsSync(airpilot)) {
  console.error('usage: node check_gcs.js PATH/TO/airpilot');
  process.exit(1);
}
const OFFBOARD = 6 << 16;
const children = [];

function fail(msg) {
  console.error('check_gcs: FAIL ' + msg);
  for (const c of children) c.kill('SIGKILL');
  process.exit(1);
}

function run(args) {
  const child = spawn(airpilot, args, { stdio: ['ignore', 'pipe', 'pipe'] });
  children.push(child);
  const r = { child, stdout: '', stderr: '' };
  child.stdout.on('data', (d) => { r.stdout += d; });
  child.stderr.on('data', (d) => { r.stderr += d; });
  r.exited = new Promise((resolve) => child.on('exit', resolve));
  return r;
}

// Messages per second of vehicle time (the time_boot_ms last seen when each came).
function rate(packets) {
  if (packets.length < 2) return 0;
  const span = packets[packets.length - 1].t - packets[0].t;
  return span > 0 ? (packets.length - 1) / (span / 1000) : Infinity;
}

async function main() {
  setTimeout(() => fail('no end after 120 s'), 120000).unref();
  const sock = dgram.createSocket('udp4');
  await new Promise((r) => sock.bind(0, '127.0.0.1', r));
  const gcsPort = sock.address().port;
  const sitl = run(['sitl', '--link', 'udpin://127.0.0.1:0', '--gcs', `udp://127.0.0.1:${gcsPort}`,
                    '--speed', '2', '--json']);
  const ready = /udpin:\/\/127\.0\.0\.1:(\d+), 2 x real time, home ([-\d.e]+,[-\d.e]+,[-\d.e]+)/;
  while (!ready.test(sitl.stderr)) {
    if (sitl.child.exitCode !== null) fail(`sitl exited ${sitl.child.exitCode}: ${sitl.stderr}`);
    await sleep(10);
  }
  const [, port, home] = ready.exec(sitl.stderr);

  // Rates on the vehicle's clock; replies to the port the GCS link sends from.
  const gcs = groundStation(sock, { clock: 'vehicle', fail });
  const { seen, send, next, command } = gcs;

  // fly on the first link, waiting for a pilot (this GCS) to arm.
  const fly = run(['fly', '--link', `udp://127.0.0.1:${port}`, '--controller', 'paper-pid',
                   '--target', '5,5,1.5', '--sitl-reset', '--origin', home, '--telemetry-timeout', '10',
                   '--arm-timeout', '30', '--json']);
  const hb = await next((e) => e.name === 'HEARTBEAT', 20000, 'HEARTBEAT on the GCS link');
  if (hb.data.type !== minimal.MavType.QUADROTOR || hb.data.autopilot !== minimal.MavAutopilot.PX4 ||
      hb.sysid !== 1) {
    fail(`not a PX4 quadrotor: type ${hb.data.type}, autopilot ${hb.data.autopilot}, sysid ${hb.sysid}`);
  }
  await send(gcs.heartbeat());
  // fly asks for OFFBOARD after its stream; the GCS sees it, then arms as a pilot would.
  await next((e) => e.name === 'HEARTBEAT' && e.data.customMode === OFFBOARD, 20000, 'OFFBOARD heartbeat');
  const ARM = common.MavCmd.COMPONENT_ARM_DISARM;
  const r = await command(ARM, [1], 'arm from the GCS');
  if (r !== common.MavResult.ACCEPTED) fail(`arming from the GCS: result ${r}`);
  const armedAt = seen.length;
  // This link's LOCAL_POSITION_NED to 10 Hz: fly's link keeps its 50 Hz (fly paces on it).
  const ri = await command(common.MavCmd.SET_MESSAGE_INTERVAL, [common.LocalPositionNed.MSG_ID, 100000],
                           'SET_MESSAGE_INTERVAL on the GCS link');
  if (ri !== common.MavResult.ACCEPTED) fail(`SET_MESSAGE_INTERVAL: result ${ri}`);
  const intervalAt = seen.length;

  const flyCode = await fly.exited;
  if (flyCode !== 0) fail(`fly exited ${flyCode}: ${fly.stderr}`);
  const flown = JSON.parse(fly.stdout);
  if (!flown.completed || !flown.per_leg[0].settled) fail(`fly did not settle: ${fly.stdout}`);
  sitl.child.kill('SIGTERM');
  const sitlCode = await sitl.exited;
  sock.close();
  if (sitlCode !== 0) fail(`sitl exited ${sitlCode}`);
  const summary = JSON.parse(sitl.stdout);
  if (!(summary.gcs && summary.gcs.packets_received >= 3)) fail(`sitl's GCS link: ${sitl.stdout}`);

  const of = (name, from, to) => seen.slice(from, to).filter((e) => e.name === name);
  const rates = {
    HEARTBEAT: rate(of('HEARTBEAT', armedAt)),  // after the one that answered ours
    ATTITUDE: rate(of('ATTITUDE', 0, intervalAt)),
    LOCAL_POSITION_NED: rate(of('LOCAL_POSITION_NED', 0, intervalAt)),
    'LOCAL_POSITION_NED after SET_MESSAGE_INTERVAL': rate(of('LOCAL_POSITION_NED', intervalAt + 5)),
  };
  const want = { HEARTBEAT: 1, ATTITUDE: 50, LOCAL_POSITION_NED: 50,
                 'LOCAL_POSITION_NED after SET_MESSAGE_INTERVAL': 10 };
  for (const [k, hz] of Object.entries(want)) {
    if (!(Math.abs(rates[k] - hz) <= 0.05 * hz)) fail(`${k} at ${rates[k].toFixed(2)} Hz on the GCS link, PX4 SITL's ${hz}`);
  }
  // The drone flew toward the target, seen on the GCS link (NED from home).
  const pos = of('LOCAL_POSITION_NED', armedAt);
  const a = pos[0].data;
  const b = pos[pos.length - 1].data;
  const moved = Math.hypot(b.x - a.x, b.y - a.y);
  if (!(moved > 5)) fail(`the GCS saw the drone move ${moved.toFixed(2)} m, 7 m to fly`);
  console.log(`check_gcs: OK (a PX4 quadrotor on the GCS link; armed from it; HEARTBEAT ` +
              `${rates.HEARTBEAT.toFixed(2)} Hz, ATTITUDE ${rates.ATTITUDE.toFixed(1)} Hz, ` +
              `LOCAL_POSITION_NED ${rates.LOCAL_POSITION_NED.toFixed(1)} Hz then ` +
              `${rates['LOCAL_POSITION_NED after SET_MESSAGE_INTERVAL'].toFixed(1)} Hz; it moved ` +
              `${moved.toFixed(2)} m while fly flew it; fly settled)`);
}

main().catch((e) => fail(e.stack || String(e)));
