// sqlite-motion's SQLite extension for Node.js (docs/install.md, "Node"):
//
//   const Database = require('better-sqlite3');
//   const motion = require('sqlite-motion');
//   const db = new Database('clips.db');
//   motion.load(db);
//   db.prepare('SELECT motion_version() AS v').get();
'use strict';

const fs = require('fs');
const path = require('path');

// The path of the extension this package carries (lib/motion.so; entry point sqlite3_motion_init).
function getLoadablePath() {
  const file = path.join(__dirname, 'lib', 'motion.so');
  if (!fs.existsSync(file)) {
    throw new Error(`sqlite-motion: the extension is missing from the package: ${file} ` +
                    '(pack it again after building the extension: docs/install.md)');
  }
  return file;
}

// Loads the extension into db: a better-sqlite3 Database, or anything with loadExtension(path)
// (node:sqlite's DatabaseSync opened with allowExtension: true).
function load(db) {
  if (!db || typeof db.loadExtension !== 'function') {
    throw new TypeError('sqlite-motion: load(db) wants a better-sqlite3 Database (a loadExtension method)');
  }
  db.loadExtension(getLoadablePath());
}

module.exports = { getLoadablePath, load };
