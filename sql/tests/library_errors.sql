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
