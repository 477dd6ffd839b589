// Loads the sqlite-motion extension into better-sqlite3 and queries it.
//
//   cd examples/node && npm install && node example.js ../../build/lib/motion.so
//
// Writes a tiny BVH clip in JavaScript, encodes it with motion_encode, reads it
// back with the scalar and table-valued functions, and checks what it printed,
// so that it doubles as a test (exit 1 on a wrong answer). Without better-sqlite3
// it exits 77 (a skipped test for ctest), or 1 under CI (CI set to anything).
'use strict';

const path = require('path');

let Database;
try {
  Database = require('better-sqlite3');
} catch (e) {
  const why = `better-sqlite3 is not installed (bash scripts/setup runs npm install in ${__dirname}): ${e.code || e.message}`;
  if (process.env.CI) {
    console.error(`FAIL: CI is set and ${why}`);
    process.exit(1);
  }
  console.log(`skip: ${why}`);
  process.exit(77);
}

const extension = path.resolve(process.argv[2] || path.join(__dirname, '../../build/lib/motion.so'));

// A two-joint skeleton, 12 frames: the hip moves along x, the leg swings.
function tinyBvh(frames) {
  const rows = [];
  for (let f = 0; f < frames; f++) rows.push(`${f * 0.5} 90 0 0 0 0 ${(f % 6) * 10 - 30} 0 0`);
  return [
    'HIERARCHY', 'ROOT Hips', '{', '  OFFSET 0 0 0',
    '  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation',
    '  JOINT Leg', '  {', '    OFFSET 0 -40 0', '    CHANNELS 3 Zrotation Xrotation Yrotation',
    '    End Site', '    {', '      OFFSET 0 -40 0', '    }', '  }', '}',
    'MOTION', `Frames: ${frames}`, 'Frame Time: 0.1', ...rows, '',
  ].join('\n');
}

function expect(what, got, want) {
  if (JSON.stringify(got) !== JSON.stringify(want)) {
    console.error(`FAIL ${what}: got ${JSON.stringify(got)}, want ${JSON.stringify(want)}`);
    process.exitCode = 1;
  }
}

const db = new Database(':memory:');
db.loadExtension(extension);

const version = db.prepare('SELECT motion_version() AS v').get().v;
console.log(`motion_version(): ${version}`);

const bvh = tinyBvh(12);
const m = db.prepare(`SELECT motion_encode(?, '{"codec":"spblf","lossless":true}') AS m`).get(bvh).m;
const info = JSON.parse(db.prepare('SELECT motion_info(?) AS j').get(m).j);
console.log(`encoded ${bvh.length} bytes of BVH into ${m.length} bytes: ${info.frames} frames, codec ${info.codec}`);
expect('frames', info.frames, 12);
expect('duration', Math.round(db.prepare('SELECT motion_duration(?) AS d').get(m).d * 1e9) / 1e9, 1.2);

const joints = db.prepare('SELECT id, name, parent FROM motion_joints(?)').all(m);
console.log('joints:', joints.map((j) => `${j.id}:${j.name}`).join(' '));
expect('joints', joints.map((j) => j.name), ['Hips', 'Leg', 'Leg_end']);

const tip = db.prepare(`SELECT frame, round(x, 6) AS x, round(y, 6) AS y FROM motion_trajectory(?, 'Leg_end', 0, 3)`).all(m);
console.log('Leg_end, frames 0..3:', tip.map((r) => `(${r.x}, ${r.y})`).join(' '));
expect('tip frames', tip.map((r) => r.frame), [0, 1, 2, 3]);
expect('tip at frame 3 (leg straight down)', [tip[3].x, tip[3].y], [1.5, 10]);

const counts = db.prepare(`SELECT (SELECT count(*) FROM motion_positions(@m)) AS p,
                                  (SELECT count(*) FROM motion_channels(@m, 2, 5)) AS c`).get({ m });
expect('row counts', counts, { p: 36, c: 36 });

const back = db.prepare('SELECT motion_decode(?) AS t').get(m).t;
expect('lossless values survive', back.split('MOTION')[1].trim().split(/\s+/).map(Number),
       bvh.split('MOTION')[1].trim().split(/\s+/).map(Number));

try {
  db.prepare('SELECT motion_frames(?) AS n').get(Buffer.from('not a stream'));
  expect('error for a bad blob', 'no error', 'an error');
} catch (e) {
  console.log(`bad blob: ${e.message}`);
  expect('error names motion', e.message.startsWith('motion: '), true);
}
db.close();
console.log(process.exitCode ? 'node example: FAILED' : 'node example: ok');
