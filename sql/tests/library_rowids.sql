-- motion_library rowids: a clip inserted without one gets one more than the
-- largest, and past 2^32 - 1 (the top, which the chunk keys hold) the smallest
-- free one; its chunk rows are keyed by it.
.read fixtures/clips.sql
.mode list
CREATE TEMP VIEW tiny AS SELECT m FROM motions WHERE name = 'tiny' AND codec = 'spblf_lossless';
CREATE VIRTUAL TABLE lib USING motion_library(name);
INSERT INTO lib(name, motion) SELECT 'a', m FROM tiny;
INSERT INTO lib(rowid, name, motion) SELECT 4294967295, 'top', m FROM tiny;
INSERT INTO lib(name, motion) SELECT 'b', m FROM tiny;
SELECT last_insert_rowid();
INSERT INTO lib(rowid, name, motion) SELECT 4, 'd', m FROM tiny;
INSERT INTO lib(name, motion) SELECT 'c', m FROM tiny;
DELETE FROM lib WHERE name = 'a';
BEGIN;
INSERT INTO lib(name, motion) VALUES ('e', (SELECT m FROM tiny));
INSERT INTO lib(name, motion) VALUES ('f', (SELECT m FROM tiny));
COMMIT;
SELECT rowid, name, frames FROM lib ORDER BY rowid;
-- Each clip's rows: its header and its one chunk, under its own rowid.
SELECT (id >> 26) & 4294967295, count(*) FROM lib_chunk GROUP BY 1 ORDER BY 1;
SELECT name, motion_frames(motion), motion_frames(clip) FROM lib WHERE from_frame = 2 ORDER BY rowid;
PRAGMA integrity_check;
