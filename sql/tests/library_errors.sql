-- motion_library refusals: each says what and where, and nothing stored is lost.
CREATE VIRTUAL TABLE bad USING motion_library(name TEXT, frames INTEGER);
CREATE VIRTUAL TABLE bad USING motion_library(x INTEGER NOT NULL);
CREATE VIRTUAL TABLE bad USING motion_library(lossless=1);
CREATE VIRTUAL TABLE lib USING motion_library(name TEXT, options='{"lossless":true}');
INSERT INTO lib(name, motion) VALUES ('one', 'HIERARCHY
ROOT a
{
	OFFSET 0 0 0
	CHANNELS 1 Xrotation
}
MOTION
Frames: 2
Frame Time: 0.1
1
2
');
INSERT INTO lib(name, motion) VALUES ('bad', 'HIERARCHY
ROOT a
{
	OFFSET 0 0 0
	CHANNELS 1 Xrotation
}
MOTION
Frames: 3
Frame Time: 0.1
1
2
');
INSERT INTO lib(name, motion) VALUES ('one', (SELECT motion FROM lib));
INSERT INTO lib(name, motion) VALUES ('blob', x'4d4f544e01020000');
INSERT INTO lib(name, motion) VALUES ('num', 3.5);
INSERT INTO lib(name) VALUES ('none');
INSERT INTO lib(motion) SELECT motion FROM lib;
INSERT INTO lib(name, motion, bytes) SELECT 'b', motion, 1 FROM lib;
UPDATE lib SET codec = 'spblf';
SELECT bvh FROM lib WHERE level = 'x';
SELECT bvh FROM lib WHERE level = -2;
SELECT bvh FROM lib WHERE level = 1;
SELECT bvh FROM lib WHERE from_frame = 1 AND to_frame = 2;
SELECT trajectory FROM lib WHERE joint = 'b';
SELECT name, frames FROM lib;
PRAGMA integrity_check;
-- One options= only; `name` is the clip's name, always TEXT; a hash is an INTEGER, never coerced.
CREATE VIRTUAL TABLE bad USING motion_library(name, options='{"codec":"spblf"}', options='{"codec":"ikbp"}');
CREATE VIRTUAL TABLE bad USING motion_library(name INTEGER);
CREATE VIRTUAL TABLE bad USING motion_library(take INTEGER, name REAL);
INSERT INTO lib(name, motion, hash) SELECT 'h1', motion, 'notanint' FROM lib WHERE name = 'one';
INSERT INTO lib(name, motion, hash) SELECT 'h2', motion, 1.5 FROM lib WHERE name = 'one';
INSERT INTO lib(name, motion, hash) SELECT 'h3', motion, x'01' FROM lib WHERE name = 'one';
UPDATE lib SET hash = '12' WHERE name = 'one';
SELECT name, typeof(hash) FROM lib;
SELECT count(*) FROM sqlite_schema WHERE name LIKE 'bad%';
-- A character of a type quoted whole.
CREATE VIRTUAL TABLE bad_type USING motion_library(take INT€);
