-- The motion_library virtual table (docs/library.md): a clip in and out,
-- frame ranges and levels, user columns, update, delete and rollback.
CREATE TABLE src(name TEXT, bvh TEXT);
INSERT INTO src VALUES ('arm', 'HIERARCHY
ROOT hip
{
	OFFSET 0 0 0
	CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
	JOINT elbow
	{
		OFFSET 0 10 0
		CHANNELS 3 Zrotation Xrotation Yrotation
		End Site
		{
			OFFSET 0 5 0
		}
	}
}
MOTION
Frames: 10
Frame Time: 0.1
0 0 0 0 0 0 0 0 0
1 0.5 0 10 0 0 5 0 0
2 1 0 20 0 0 10 0 0
3 1.5 0 30 0 0 15 0 0
4 2 0 40 0 0 20 0 0
5 2.5 0 50 0 0 25 0 0
6 3 0 60 0 0 30 0 0
7 3.5 0 70 0 0 35 0 0
8 4 0 80 0 0 40 0 0
9 4.5 0 90 0 0 45 0 0
');
CREATE VIRTUAL TABLE lib USING motion_library(name TEXT, take INTEGER, options='{"codec":"spblf","lossless":true,"segment":4}');
INSERT INTO lib(name, take, motion) SELECT name, 1, bvh FROM src;
INSERT INTO lib(name, take, motion) SELECT 'arm2', 2, motion FROM lib WHERE name = 'arm';
SELECT rowid, name, take, frames, frame_time, codec, mode, levels, bytes FROM lib;
SELECT * FROM lib;
-- The shadow rows: a header and three 4-frame chunks per clip.
SELECT count(*) FROM lib_clip;
SELECT count(*) FROM lib_chunk;
SELECT bvh = (SELECT bvh FROM src) FROM lib WHERE name = 'arm';
-- Frames 3..5, and level 1 (every other frame).
SELECT substr(bvh, instr(bvh, 'Frames:')) FROM lib WHERE name = 'arm' AND from_frame = 3 AND to_frame = 5;
SELECT substr(bvh, instr(bvh, 'Frames:')) FROM lib WHERE name = 'arm' AND level = 1;
SELECT name, from_frame, to_frame, level FROM lib WHERE name = 'arm2' AND from_frame = 8;
SELECT length(clip) < length(motion) FROM lib WHERE name = 'arm' AND from_frame = 0 AND to_frame = 3;
SELECT trajectory FROM lib WHERE name = 'arm' AND joint = 'elbow_end' AND from_frame = 0 AND to_frame = 2;
SELECT trajectory FROM lib WHERE name = 'arm' AND joint = 1 AND from_frame = 9;
SELECT trajectory IS NULL FROM lib WHERE name = 'arm';
-- Update, delete, rollback.
UPDATE lib SET take = 7 WHERE name = 'arm2';
SELECT name, take FROM lib ORDER BY name;
BEGIN;
DELETE FROM lib WHERE name = 'arm';
SELECT count(*), (SELECT count(*) FROM lib_chunk) FROM lib;
ROLLBACK;
SELECT count(*), (SELECT count(*) FROM lib_chunk) FROM lib;
DELETE FROM lib WHERE take = 7;
SELECT count(*), (SELECT count(*) FROM lib_chunk) FROM lib;
PRAGMA integrity_check;
DROP TABLE lib;
SELECT count(*) FROM sqlite_schema WHERE name LIKE 'lib%';
-- The result columns are streams the motion_* functions take.
CREATE VIRTUAL TABLE lib2 USING motion_library(name TEXT, options='{"codec":"spblf","lossless":true,"segment":4}');
INSERT INTO lib2(name, motion) SELECT name, bvh FROM src;
SELECT motion_frames(clip), motion_frames(motion) FROM lib2 WHERE name = 'arm' AND from_frame = 3 AND to_frame = 5;
SELECT motion_frames(clip) FROM lib2 WHERE level = 2;
