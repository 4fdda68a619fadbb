// The gym's MAVLink codec against node-mavlink (the version package-lock.json pins), with
// mavlink_codec_tool (tests/mavlink/mavlink_codec_tool.cc) as our side:
//   1. our tables equal node-mavlink's (name, CRC_EXTRA, length, every field's offset and type);
//   2. node-mavlink's splitter takes every frame we emit (CRC valid) and decodes every field equal;
//   3. our decoder reads back every field of what node-mavlink encodes (v2, v1, all-zero = len 0);
//   4. 10,000 random and bit-flipped datagrams at our udpin endpoint: it keeps answering, and
//      counts each one as a dropped datagram with its reason.
// Usage: node check_codec.js PATH/TO/mavlink_codec_tool. Exit 0, or 1 naming what differs.
'use strict';

const fs = require('fs');
const { spawn, spawnSync } = require('child_process');

const { requireNodeMavlink } = require('./ground_station');

const {
  MavLinkPacketSplitter, MavLinkPacketParser, MavLinkProtocolV1, MavLinkProtocolV2, x25crc,
  MSG_ID_MAGIC_NUMBER, minimal, common,
} = requireNodeMavlink('check_codec');
const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY };

const tool = process.argv[2];
if (!tool || !fs.existsSync(tool)) {
  console.error('usage: node check_codec.js PATH/TO/mavlink_codec_tool');
  process.exit(1);
}

let failures = 0;
function fail(msg) {
  if (failures < 30) console.error('FAIL ' + msg);
  failures++;
}
function check(cond, msg) {
  if (!cond) fail(msg);
}

function runTool(args, input) {
  const r = spawnSync(tool, args, { input, encoding: 'utf8', maxBuffer: 1 << 28 });
  if (r.status !== 0) throw new Error(`${tool} ${args.join(' ')}: exit ${r.status}: ${r.stderr}`);
  return r.stdout.split('\n').filter((l) => l.length > 0);
}

// "NAME a=1 b=2" -> { name, fields: { a: '1', b: '2' }, header: { _v: '2', ... } }
function parseText(tokens) {
  const out = { name: null, fields: {}, header: {} };
  for (const t of tokens) {
    const eq = t.indexOf('=');
    if (eq < 0) {
      out.name = t;
    } else if (t.startsWith('_')) {
      out.header[t.slice(0, eq)] = t.slice(eq + 1);
    } else {
      out.fields[t.slice(0, eq)] = t.slice(eq + 1);
    }
  }
  return out;
}

function baseType(type) {
  return type === 'uint8_t_mavlink_version' ? 'uint8_t' : type.replace('[]', '');
}

function hexToLatin1(hex) {
  return Buffer.from(hex, 'hex').toString('latin1');
}

// Our text of one field equals node-mavlink's value.
function sameValue(field, text, value) {
  const t = baseType(field.type);
  if (text === undefined) return false;
  if (t === 'char') return hexToLatin1(text) === value;
  const one = (s, v) => {
    if (t === 'float') return Object.is(Math.fround(parseFloat(s)), Math.fround(v)) ||
                              (Math.fround(parseFloat(s)) === Math.fround(v));
    if (t === 'double') return parseFloat(s) === v;
    if (t === 'int64_t' || t === 'uint64_t') return BigInt(s) === BigInt(v);
    return Number(s) === v;
  };
  if (field.length > 0) {
    const parts = text.split(',');
    return parts.length === field.length && parts.every((s, i) => one(s, value[i]));
  }
  return one(text, value);
}

function compareFields(where, cls, ourFields, nodeData) {
  const names = new Set(Object.keys(ourFields));
  for (const f of cls.FIELDS) {
    if (!sameValue(f, ourFields[f.source], nodeData[f.name])) {
      fail(`${where}: ${cls.MSG_NAME}.${f.source}: ours ${ourFields[f.source]}, ` +
           `node-mavlink ${String(nodeData[f.name])}`);
    }
    names.delete(f.source);
  }
  check(names.size === 0, `${where}: ${cls.MSG_NAME}: fields node-mavlink lacks: ${[...names]}`);
}

// 1. The tables.
function checkTables() {
  const ids = [];
  for (const line of runTool(['table'])) {
    const [name, ...rest] = line.split(' ');
    const head = parseText(rest.filter((t) => t.includes('=')));
    const id = Number(head.fields.id);
    ids.push(id);
    const cls = REGISTRY[id];
    if (!cls) {
      fail(`table: node-mavlink has no message ${id} (${name})`);
      continue;
    }
    check(cls.MSG_NAME === name, `table ${id}: name ${name} vs ${cls.MSG_NAME}`);
    check(cls.MAGIC_NUMBER === Number(head.fields.crc_extra),
          `table ${name}: CRC_EXTRA ${head.fields.crc_extra} vs ${cls.MAGIC_NUMBER}`);
    check(MSG_ID_MAGIC_NUMBER[id] === cls.MAGIC_NUMBER, `table ${name}: MSG_ID_MAGIC_NUMBER`);
    check(cls.PAYLOAD_LENGTH === Number(head.fields.max),
          `table ${name}: length ${head.fields.max} vs ${cls.PAYLOAD_LENGTH}`);
    const ours = rest.filter((t) => t.includes(':')).map((t) => t.split(':'));
    check(ours.length === cls.FIELDS.length, `table ${name}: ${ours.length} fields vs ` +
          `${cls.FIELDS.length}`);
    cls.FIELDS.forEach((f, i) => {
      const o = ours[i] || [];
      const theirs = [f.source, baseType(f.type) + (f.length ? '[]' : ''), String(f.length),
                      String(f.offset), f.extension ? 'ext' : 'base'];
      check(o.join(':') === theirs.join(':'),
            `table ${name}: field ${i}: ours ${o.join(':')}, node-mavlink ${theirs.join(':')}`);
    });
  }
  return ids;
}

async function splitAndParse(buffers) {
  const crcErrors = [];
  const splitter = new MavLinkPacketSplitter({}, { onCrcError: (b) => crcErrors.push(b) });
  const parser = splitter.pipe(new MavLinkPacketParser());
  const packets = [];
  parser.on('data', (p) => packets.push(p));
  const done = new Promise((resolve) => parser.on('end', resolve));
  for (const b of buffers) splitter.write(b);
  splitter.end();
  await done;
  return { packets, splitter, crcErrors };
}

// 2. What we emit, node-mavlink decodes.
async function checkOursToNode() {
  const lines = runTool(['emit', '2024', '60']);
  const expected = lines.map((l) => {
    const [hex, ...rest] = l.split(' ');
    return { buf: Buffer.from(hex, 'hex'), text: parseText(rest) };
  });
  for (const e of expected) {
    const msgid = e.buf[7] | (e.buf[8] << 8) | (e.buf[9] << 16);
    check(x25crc(e.buf, 1, 2, MSG_ID_MAGIC_NUMBER[msgid]) === e.buf.readUInt16LE(e.buf.length - 2),
          `ours->node: ${e.text.name}: x25crc differs`);
  }
  const { packets, splitter, crcErrors } = await splitAndParse(expected.map((e) => e.buf));
  check(splitter.validPackages === expected.length,
        `ours->node: node-mavlink took ${splitter.validPackages} of ${expected.length} frames`);
  check(splitter.invalidPackages === 0 && crcErrors.length === 0,
        `ours->node: ${splitter.invalidPackages} CRC errors`);
  check(splitter.unknownPackagesCount === 0, 'ours->node: unknown packets');
  const n = Math.min(packets.length, expected.length);
  for (let i = 0; i < n; i++) {
    const p = packets[i];
    const cls = REGISTRY[p.header.msgid];
    check(cls && cls.MSG_NAME === expected[i].text.name, `ours->node: packet ${i} is ${cls && cls.MSG_NAME}`);
    if (!cls) continue;
    compareFields(`ours->node #${i}`, cls, expected[i].text.fields, p.protocol.data(p.payload, cls));
  }
  return expected.length;
}

// Random values for a node-mavlink message object, by field type; seeded (mulberry32), so
// that a failure repeats.
let seed = 20251224;
function random() {
  seed = (seed + 0x6d2b79f5) | 0;
  let t = seed;
  t = Math.imul(t ^ (t >>> 15), t | 1);
  t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
  return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
}
function randomInt(lo, hi) {
  return lo + Math.floor(random() * (hi - lo + 1));
}
function randomFloat() {
  const r = random();
  if (r < 0.25) return 0;
  if (r < 0.5) {
    const b = Buffer.alloc(4);
    let v;
    do {
      b.writeUInt32LE(randomInt(0, 0xffffffff));
      v = b.readFloatLE(0);
    } while (!Number.isFinite(v));
    return v;
  }
  return Math.fround(random() * 2e4 - 1e4);
}
function randomValue(type, length) {
  const t = baseType(type);
  const one = () => {
    if (random() < 0.2 && t !== 'char') return t.endsWith('64_t') ? 0n : 0;
    switch (t) {
      case 'uint8_t': return randomInt(0, 255);
      case 'int8_t': return randomInt(-128, 127);
      case 'uint16_t': return randomInt(0, 65535);
      case 'int16_t': return randomInt(-32768, 32767);
      case 'uint32_t': return randomInt(0, 0xffffffff);
      case 'int32_t': return randomInt(-0x80000000, 0x7fffffff);
      case 'float': return randomFloat();
      case 'double': return random() * 1e6;
      case 'uint64_t': return BigInt.asUintN(64, BigInt(randomInt(0, 0xffffffff)) << 32n |
                                                 BigInt(randomInt(0, 0xffffffff)));
      case 'int64_t': return BigInt.asIntN(64, BigInt(randomInt(0, 0xffffffff)) << 32n |
                                               BigInt(randomInt(0, 0xffffffff)));
      default: throw new Error('no random value for ' + type);
    }
  };
  if (t === 'char') {
    let s = '';
    const n = randomInt(0, length);
    for (let i = 0; i < n; i++) s += String.fromCharCode(randomInt(32, 126));
    return s;
  }
  if (length > 0) return Array.from({ length }, one);
  return one();
}

function zeroValue(type, length) {
  const t = baseType(type);
  if (t === 'char') return '';
  const one = t.endsWith('64_t') ? 0n : 0;
  return length > 0 ? Array.from({ length }, () => one) : one;
}

// 3. What node-mavlink encodes, we decode.
function checkNodeToOurs(ids) {
  const sent = [];
  let seq = 0;
  for (const id of ids) {
    const cls = REGISTRY[id];
    for (let i = 0; i < 60; ++i) {
      const m = new cls();
      const zero = i % 10 === 0;  // all zero: node-mavlink sends len 0
      for (const f of cls.FIELDS) {
        // (node-mavlink's defaults for enum fields are names, not numbers: set every field)
        m[f.name] = zero ? zeroValue(f.type, f.length) : randomValue(f.type, f.length);
      }
      const v1 = id < 256 && i % 3 === 1;
      const sysid = randomInt(1, 255);
      const compid = randomInt(1, 255);
      const proto = v1 ? new MavLinkProtocolV1(sysid, compid) : new MavLinkProtocolV2(sysid, compid);
      const buf = proto.serialize(m, seq & 0xff);
      sent.push({ buf, cls, m, v1, sysid, compid, seq: seq & 0xff, zero });
      seq++;
    }
  }
  const out = runTool(['decode'], sent.map((s) => s.buf.toString('hex')).join('\n') + '\n');
  check(out.length === sent.length, `node->ours: ${out.length} lines for ${sent.length} frames`);
  let zeroLength = 0;
  for (let i = 0; i < Math.min(out.length, sent.length); i++) {
    const s = sent[i];
    const got = parseText(out[i].split(' '));
    if (out[i].startsWith('drop')) {
      fail(`node->ours #${i}: ${s.cls.MSG_NAME} ${s.v1 ? 'v1' : 'v2'} dropped (${out[i]}): ` +
           s.buf.toString('hex'));
      continue;
    }
    check(got.name === s.cls.MSG_NAME, `node->ours #${i}: ${got.name} for ${s.cls.MSG_NAME}`);
    check(got.header._v === (s.v1 ? '1' : '2') && Number(got.header._seq) === s.seq &&
          Number(got.header._sysid) === s.sysid && Number(got.header._compid) === s.compid,
          `node->ours #${i}: header ${JSON.stringify(got.header)}`);
    if (got.header._len === '0') zeroLength++;
    const nodeValues = {};
    for (const f of s.cls.FIELDS) nodeValues[f.name] = s.m[f.name];
    compareFields(`node->ours #${i}`, s.cls, got.fields, nodeValues);
  }
  check(zeroLength > 0, 'node->ours: no frame of payload length 0 was tried');
  return sent.length;
}

// 4. Hostile datagrams at our listening endpoint.
async function checkFuzz() {
  const dgram = require('dgram');
  const { PassThrough } = require('stream');
  const child = spawn(tool, ['listen'], { stdio: ['ignore', 'pipe', 'inherit'] });
  let stdout = '';
  child.stdout.on('data', (d) => { stdout += d; });
  const exited = new Promise((resolve) => child.on('exit', (code) => resolve(code)));
  while (!/port \d+\n/.test(stdout)) await new Promise((r) => setTimeout(r, 10));
  const port = Number(/port (\d+)/.exec(stdout)[1]);

  const sock = dgram.createSocket('udp4');
  const input = new PassThrough();
  const replies = [];
  let wake = null;
  input.pipe(new MavLinkPacketSplitter()).pipe(new MavLinkPacketParser()).on('data', (p) => {
    if (p.header.msgid === common.TimeSync.MSG_ID) {
      replies.push(p.protocol.data(p.payload, common.TimeSync));
      if (wake) wake();
    }
  });
  sock.on('message', (msg) => input.write(msg));
  await new Promise((r) => sock.bind(0, '127.0.0.1', r));
  const send = (buf) => new Promise((r, j) => sock.send(buf, port, '127.0.0.1', (e) => e ? j(e) : r()));

  const proto = new MavLinkProtocolV2(255, 190);
  const kinds = [common.SetPositionTargetLocalNed, common.CommandLong, minimal.Heartbeat,
                 common.LocalPositionNed, common.StatusText];
  let expectBadCrc = 0, expectTruncated = 0, valid = 0;
  const total = 10000;
  for (let i = 0; i < total; i++) {
    let d;
    if (i % 5 === 0) {  // random bytes, empty ones too
      d = Buffer.alloc(randomInt(0, 120));
      for (let k = 0; k < d.length; k++) d[k] = randomInt(0, 255);
    } else {  // a node-mavlink frame with one bit flipped
      const cls = kinds[i % kinds.length];
      const m = new cls();
      for (const f of cls.FIELDS) m[f.name] = randomValue(f.type, f.length);
      d = Buffer.from(proto.serialize(m, i & 0xff));
      const at = randomInt(0, d.length - 1);
      const bit = randomInt(0, 7);
      d[at] ^= 1 << bit;
      if (at >= 10) expectBadCrc++;  // payload or checksum: the frame is whole, its CRC wrong
      if (at === 2 && bit === 0) expectTruncated++;  // "signed": 13 bytes short
    }
    await send(d);
    if (i % 100 === 99) {  // the endpoint must still answer
      const req = new common.TimeSync();
      req.tc1 = 0n;
      req.ts1 = BigInt(i);
      const before = replies.length;
      await send(proto.serialize(req, 0));
      valid++;
      const got = await new Promise((resolve) => {
        const timer = setTimeout(() => resolve(false), 10000);
        wake = () => { clearTimeout(timer); resolve(true); };
        if (replies.length > before) wake();
      });
      wake = null;
      if (!got || replies[replies.length - 1].ts1 !== BigInt(i)) {
        fail(`fuzz: no TIMESYNC answer after datagram ${i}`);
        break;
      }
    }
  }
  const end = new common.StatusText();
  end.text = 'end';
  await send(proto.serialize(end, 1));
  valid++;
  const code = await exited;
  sock.close();
  check(code === 0, `fuzz: mavlink_codec_tool listen exited ${code}`);
  const stats = parseText(stdout.split('\n').filter((l) => l.startsWith('datagrams='))[0]?.split(' ') || []).fields;
  const n = (k) => Number(stats[k]);
  check(n('datagrams') === total + valid, `fuzz: ${n('datagrams')} datagrams seen of ${total + valid}`);
  check(n('packets') === valid, `fuzz: ${n('packets')} packets delivered, ${valid} were valid`);
  check(n('datagrams_dropped') === total, `fuzz: ${n('datagrams_dropped')} dropped of ${total}`);
  const reasons = Object.keys(stats).filter((k) => k.startsWith('datagram_'));
  const byReason = reasons.reduce((s, k) => s + n(k), 0);
  check(byReason === total, `fuzz: reasons add up to ${byReason}, not ${total}`);
  check(n('datagram_bad_crc') >= expectBadCrc,
        `fuzz: ${n('datagram_bad_crc')} bad CRC, at least ${expectBadCrc} expected`);
  check(n('datagram_truncated') >= expectTruncated,
        `fuzz: ${n('datagram_truncated')} truncated, at least ${expectTruncated} expected`);
  console.log(`fuzz: ${total} hostile datagrams, all dropped: ` +
              reasons.map((k) => `${k.slice(9)} ${stats[k]}`).join(', '));
}

async function main() {
  const guard = setTimeout(() => { console.error('check_codec: no end after 240 s'); process.exit(1); }, 240000);
  const ids = checkTables();
  console.log(`tables: ${ids.length} messages agree with node-mavlink`);
  const a = await checkOursToNode();
  console.log(`ours -> node-mavlink: ${a} frames decoded, every field equal`);
  const b = checkNodeToOurs(ids);
  console.log(`node-mavlink -> ours: ${b} frames (v1, v2, len 0) decoded, every field equal`);
  await checkFuzz();
  clearTimeout(guard);
  if (failures) {
    console.error(`check_codec: ${failures} failure(s)`);
    process.exit(1);
  }
  console.log('check_codec: OK');
}

main().catch((e) => { console.error('check_codec:', e); process.exit(1); });
