// A ground station written with node-mavlink, as MAVROS drives PX4, against our PX4 endpoint
// over loopback UDP in real time: `mavlink_codec_tool vehicle` (Px4Endpoint alone, the vehicle
// standing still) or `airpilot sitl` (the drone flying; it must move north in LOCAL_POSITION_NED):
//   it sees a PX4 quadrotor; OFFBOARD without a stream is TEMPORARILY_REJECTED once armed;
//   after a second of 20 Hz setpoints OFFBOARD is accepted and the HEARTBEAT shows it;
//   SET_MESSAGE_INTERVAL sets LOCAL_POSITION_NED to 50 Hz; the stream stopped, the failsafe comes
//   within COM_OF_LOSS_T (1 s) + 0.2 s of the last setpoint (wall clock: the bound); the
//   stream back, OFFBOARD returns.
// Usage: node check_endpoint.js PATH/TO/mavlink_codec_tool | PATH/TO/airpilot. Exit 0, or 1
// naming what failed.
'use strict';

const fs = require('fs');
const path = require('path');
const dgram = require('dgram');
const { spawn } = require('child_process');
const { requireNodeMavlink, groundStation, sleep } = require('./ground_station');

const { minimal, common } = requireNodeMavlink('check_endpoint');

const tool = process.argv[2];
if (!tool || !fs.existsSync(tool)) {
  console.error('usage: node check_endpoint.js PATH/TO/mavlink_codec_tool | PATH/TO/airpilot');
  process.exit(1);
}
const OFFBOARD = 6 << 16;
const HOLD = (4 << 16) | (3 << 24);

function fail(msg) {
  console.error('check_endpoint: FAIL ' + msg);
  process.exit(1);
}

async function main() {
  setTimeout(() => fail('no end after 60 s'), 60000).unref();
  // `airpilot` itself: `airpilot sitl`, the drone flying (its streams at their rates, from the
  // physics steps; agent rate 100 Hz here); else mavlink_codec_tool's vehicle, standing still.
  const sitl = path.basename(tool) === 'airpilot';
  const args = sitl ? ['sitl', '--link', 'udpin://127.0.0.1:0', '--set', 'task.agent_rate_hz=100']
                    : ['vehicle'];
  const child = spawn(tool, args, { stdio: ['ignore', 'pipe', 'pipe'] });
  let stdout = '';
  let stderr = '';
  child.stdout.on('data', (d) => { stdout += d; });
  child.stderr.on('data', (d) => { stderr += d; process.stderr.write(d); });
  const exited = new Promise((resolve) => child.on('exit', resolve));
  const portLine = sitl ? /udpin:\/\/127\.0\.0\.1:(\d+)/ : /port (\d+)\n/;
  while (!portLine.test(sitl ? stderr : stdout)) {
    if (child.exitCode !== null) fail(`${tool} ${args.join(' ')} exited ${child.exitCode}`);
    await sleep(10);
  }
  const port = Number(portLine.exec(sitl ? stderr : stdout)[1]);

  const sock = dgram.createSocket('udp4');
  const gcs = groundStation(sock, { clock: 'wall', to: port, fail });
  const { seen, send, next, command } = gcs;
  await new Promise((r) => sock.bind(0, '127.0.0.1', r));
  const heartbeat = (pred, ms, what) =>
    next((e) => e.name === 'HEARTBEAT' && pred(e.data), ms, what);

  // A GCS heartbeat first: the vehicle latches onto us.
  const hb = heartbeat(() => true, 3000, 'HEARTBEAT');
  await send(gcs.heartbeat());
  const first = (await hb).data;
  if (first.type !== minimal.MavType.QUADROTOR || first.autopilot !== minimal.MavAutopilot.PX4) {
    fail(`not a PX4 quadrotor: type ${first.type}, autopilot ${first.autopilot}`);
  }

  const ARM = common.MavCmd.COMPONENT_ARM_DISARM;
  const SET_MODE = common.MavCmd.DO_SET_MODE;
  const { ACCEPTED, TEMPORARILY_REJECTED } = common.MavResult;
  if ((await command(ARM, [1], 'arm')) !== ACCEPTED) fail('arming in Hold refused');
  let r = await command(SET_MODE, [129, 6], 'OFFBOARD without a stream');
  if (r !== TEMPORARILY_REJECTED) fail(`OFFBOARD without a stream: result ${r}, not TEMPORARILY_REJECTED`);

  // Stream 20 Hz velocity setpoints (MAVSDK's mask: velocity + yaw) for more than a second.
  let streaming = true;
  const sp = new common.SetPositionTargetLocalNed();
  sp.targetSystem = 1;
  sp.targetComponent = 1;
  sp.coordinateFrame = common.MavFrame.LOCAL_NED;
  sp.typeMask = 2503;
  sp.vx = 1;  // north, climbing
  sp.vz = -0.5;
  let lastSent = 0;
  const timer = setInterval(() => {
    if (!streaming) return;
    lastSent = Date.now();
    send(sp);
  }, 50);
  await sleep(1200);
  r = await command(SET_MODE, [129, 6], 'OFFBOARD with a stream');
  if (r !== ACCEPTED) fail(`OFFBOARD with a stream: result ${r}`);
  await heartbeat((d) => d.customMode === OFFBOARD && d.baseMode === 145, 2500, 'OFFBOARD heartbeat');

  r = await command(common.MavCmd.SET_MESSAGE_INTERVAL, [common.LocalPositionNed.MSG_ID, 20000],
                    'SET_MESSAGE_INTERVAL');
  if (r !== ACCEPTED) fail(`SET_MESSAGE_INTERVAL: result ${r}`);
  const from = Date.now();
  await sleep(1000);
  const positions = seen.filter((e) => e.name === 'LOCAL_POSITION_NED' && e.t >= from);
  const rate = positions.length;
  if (rate < 35 || rate > 65) fail(`LOCAL_POSITION_NED at ${rate} Hz, 50 asked`);
  const moved = positions[rate - 1].data.x - positions[0].data.x;
  if (sitl && !(moved > 0.5)) fail(`the drone moved ${moved} m north in a second at 1 m/s`);

  // Stop the stream: the failsafe within COM_OF_LOSS_T + 0.2 s of the last setpoint.
  const failsafe = next((e) => e.name === 'STATUSTEXT' && e.data.text.startsWith('Failsafe'),
                        5000, 'failsafe STATUSTEXT');
  streaming = false;
  const fsAt = (await failsafe).t;
  const after = (fsAt - lastSent) / 1000;
  if (after < 0.95 || after > 1.2) fail(`failsafe ${after.toFixed(3)} s after the last setpoint`);
  await heartbeat((d) => d.customMode === HOLD && d.systemStatus === minimal.MavState.CRITICAL,
                  2500, 'Hold heartbeat in failsafe');
  // The stream back: OFFBOARD again.
  streaming = true;
  await heartbeat((d) => d.customMode === OFFBOARD && d.systemStatus === minimal.MavState.ACTIVE,
                  2500, 'OFFBOARD heartbeat after the stream came back');
  clearInterval(timer);
  if ((await command(ARM, [0, 21196], 'forced disarm')) !== ACCEPTED) fail('forced disarm refused');

  if (sitl) {
    child.kill('SIGTERM');  // sitl runs until a signal, then exits 0 with its summary
  } else {
    const end = new common.StatusText();
    end.text = 'end';
    await send(end);
  }
  const code = await exited;
  sock.close();
  if (code !== 0) fail(`${tool} ${args.join(' ')} exited ${code}`);
  const gap = /failsafe after ([\d.]+)/.exec(stdout);
  console.log(`check_endpoint${sitl ? ' (airpilot sitl)' : ''}: OK (failsafe ${after.toFixed(3)} s ` +
              'after the last setpoint sent' +
              (gap ? `; vehicle time from the last setpoint ${Number(gap[1]).toFixed(3)} s` : '') +
              `; LOCAL_POSITION_NED at ${rate} Hz` + (sitl ? `; ${moved.toFixed(2)} m north in 1 s)` : ')'));
}

main().catch((e) => fail(e.stack || String(e)));
