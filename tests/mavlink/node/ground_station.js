// What this folder's node-mavlink ground stations (check_endpoint.js, check_gcs.js) share:
// node-mavlink itself, and a ground station's side of a UDP link to a vehicle, written once.
'use strict';

const fs = require('fs');
const path = require('path');
const { PassThrough } = require('stream');

// node-mavlink, or exit 1 naming `script` and how to install it.
function requireNodeMavlink(script) {
  if (!fs.existsSync(path.join(__dirname, 'node_modules', 'node-mavlink'))) {
    console.error(`${script}: node-mavlink is not installed in ${path.join(__dirname, 'node_modules')}: ` +
                  'run `bash scripts/setup.sh` (it runs `npm ci` there)');
    process.exit(1);
  }
  return require('node-mavlink');
}

// A ground station (sysid 255, compid 190, as QGroundControl) on `sock`, a UDP socket:
//   seen: every message heard, in order, as { t, name, data, sysid }; t is the vehicle's last
//     time_boot_ms heard (clock 'vehicle') or the wall clock in ms (clock 'wall');
//   send(msg): to 127.0.0.1 port `to`, or without `to` to the port the vehicle last sent from;
//   next(pred, ms, what): the first message heard from now on for which pred holds, or
//     fail(`no WHAT within MS ms`);
//   command(cmd, params, what): a COMMAND_LONG to 1/1 and its COMMAND_ACK's result; fails unless
//     the ACK comes back addressed to this station;
//   heartbeat(): this station's HEARTBEAT (a GCS), which makes a udpin vehicle latch onto it.
function groundStation(sock, { clock, to, fail }) {
  const { MavLinkPacketSplitter, MavLinkPacketParser, MavLinkProtocolV2, minimal, common } =
      requireNodeMavlink('ground_station');
  const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY };
  const input = new PassThrough();
  const seen = [];
  const waiters = [];
  let vehicleMs = 0;
  let from = null;  // the vehicle's port (sitl's --gcs link sends from an ephemeral one)
  input.pipe(new MavLinkPacketSplitter()).pipe(new MavLinkPacketParser()).on('data', (p) => {
    const cls = REGISTRY[p.header.msgid];
    if (!cls) return;
    const data = p.protocol.data(p.payload, cls);
    if (data.timeBootMs !== undefined) vehicleMs = data.timeBootMs;
    const e = { t: clock === 'vehicle' ? vehicleMs : Date.now(), name: cls.MSG_NAME, data,
                sysid: p.header.sysid };
    seen.push(e);
    for (const w of waiters.slice()) w(e);
  });
  sock.on('message', (m, rinfo) => {
    from = rinfo.port;
    input.write(m);
  });
  const proto = new MavLinkProtocolV2(255, 190);
  let seq = 0;
  const send = (msg) => new Promise((r, j) =>
    sock.send(proto.serialize(msg, seq++ & 0xff), to === undefined ? from : to, '127.0.0.1',
              (e) => (e ? j(e) : r())));
  const next = (pred, ms, what) => new Promise((resolve) => {
    const w = (e) => {
      if (!pred(e)) return;
      waiters.splice(waiters.indexOf(w), 1);
      clearTimeout(timer);
      resolve(e);
    };
    const timer = setTimeout(() => fail(`no ${what} within ${ms} ms`), ms);
    waiters.push(w);
  });
  const command = async (cmd, params, what) => {
    const c = new common.CommandLong();
    c.targetSystem = 1;
    c.targetComponent = 1;
    c.command = cmd;
    params.forEach((v, i) => { c[`_param${i + 1}`] = v; });
    const ack = next((e) => e.name === 'COMMAND_ACK' && e.data.command === cmd, 5000, `ACK of ${what}`);
    await send(c);
    const a = (await ack).data;
    if (a.targetSystem !== 255 || a.targetComponent !== 190) fail(`${what}: ACK not addressed to the GCS`);
    return a.result;
  };
  const heartbeat = () => {
    const hb = new minimal.Heartbeat();
    hb.type = minimal.MavType.GCS;
    hb.autopilot = minimal.MavAutopilot.INVALID;
    hb.mavlinkVersion = 3;
    return hb;
  };
  return { seen, send, next, command, heartbeat };
}

function sleep(ms) {
  return new Promise((r) => setTimeout(r, ms));
}

module.exports = { requireNodeMavlink, groundStation, sleep };
