// npm pack's prepack step: copies the built extension into lib/motion.so, from
// $SQLITE_MOTION_LOADABLE, else ../../build/lib/motion.so (the release preset's).
'use strict';

const fs = require('fs');
const path = require('path');

const root = path.join(__dirname, '..');
const from = process.env.SQLITE_MOTION_LOADABLE || path.join(root, '..', '..', 'build', 'lib', 'motion.so');
if (!fs.existsSync(from)) {
  console.error(`sqlite-motion: no extension at ${path.resolve(from)}: build it first ` +
                '(cmake --preset release && cmake --build build) or set SQLITE_MOTION_LOADABLE');
  process.exit(1);
}
fs.mkdirSync(path.join(root, 'lib'), { recursive: true });
fs.copyFileSync(from, path.join(root, 'lib', 'motion.so'));
console.log(`sqlite-motion: packed ${path.resolve(from)} as lib/motion.so`);
