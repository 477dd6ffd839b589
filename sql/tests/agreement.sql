-- What agrees with what (docs/sql.md): a level-0 preview is the stream itself;
-- a preview at a level, and a library clip of a level or a range, are within
-- the stream's bound of the frames the stream itself decodes to there (equal
-- for the progressive codecs' levels, whose previews copy the stream's bands).
-- Lines: codec, level (or part), whether the largest distance of a joint or
-- End Site is within the bound 0.5, and whether it is 0 (or the BVH equal).
.read fixtures/clips.sql
.mode list
CREATE TEMP TABLE s(codec TEXT, m BLOB);
INSERT INTO s WITH c(codec) AS (VALUES ('ikbp'), ('ibkf'), ('spblf'), ('fkbc'), ('dwt'))
SELECT c.codec, motion_encode(clip.bvh, json_object('codec', c.codec, 'max_error', 0.5, 'segment', 64))
FROM clip, c WHERE clip.name = 'long';
INSERT INTO s SELECT codec, m FROM motions WHERE name = 'long' AND codec IN ('spblf_step', 'ikbp_lossless');
-- Positions to compare: side a against side b of each (id, part), frames in the clip's numbering.
CREATE TEMP TABLE p(side TEXT, id INTEGER, part TEXT, frame INTEGER, joint TEXT, x REAL, y REAL, z REAL);
CREATE INDEX p_key ON p(id, part, side, frame, joint);
-- The largest distance between sides a and b of each (id, part), and whether every row of
-- each side has its match on the other.
CREATE TEMP VIEW farthest AS
SELECT a.id, a.part, max(sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z))) AS d,
       count(b.frame) = count(*) AND count(*) = (SELECT count(*) FROM p c WHERE c.id = a.id AND c.part = a.part
                                                 AND c.side = 'b') AS matched
FROM p a LEFT JOIN p b ON b.id = a.id AND b.part = a.part AND b.side = 'b' AND b.frame = a.frame AND b.joint = a.joint
WHERE a.side = 'a' GROUP BY a.id, a.part;
.print == motion_preview(m, 0) is m, byte for byte
SELECT codec, json_extract(motion_info(m), '$.mode'), motion_preview(m, 0) = m FROM s ORDER BY rowid;
.print == motion_preview(m, L) against motion_positions(m, NULL, NULL, L)
CREATE TEMP TABLE previews AS WITH l(level) AS (VALUES (1), (2), (3))
SELECT s.rowid AS id, l.level, motion_preview(s.m, l.level) AS m FROM s, l;
INSERT INTO p SELECT 'a', v.id, v.level, q.frame << v.level, q.joint, q.x, q.y, q.z
FROM previews v, motion_positions(v.m) q;
INSERT INTO p SELECT 'b', v.id, v.level, q.frame, q.joint, q.x, q.y, q.z
FROM previews v, s, motion_positions(s.m, NULL, NULL, v.level) q WHERE s.rowid = v.id;
SELECT s.codec, f.part, f.matched AND f.d <= 0.5, f.d = 0 FROM farthest f JOIN s ON s.rowid = f.id ORDER BY f.id, f.part;
.print == a library's bvh against motion_decode(clip), of the same row
DELETE FROM p;
CREATE VIRTUAL TABLE lib USING motion_library(name);
INSERT INTO lib(rowid, name, motion) SELECT rowid, codec, m FROM s;
CREATE TEMP TABLE got AS
SELECT rowid AS id, 'whole' AS part, bvh, clip FROM lib
UNION ALL SELECT rowid, 'level 1', bvh, clip FROM lib WHERE level = 1
UNION ALL SELECT rowid, 'level 3', bvh, clip FROM lib WHERE level = 3
UNION ALL SELECT rowid, 'frames 10..300', bvh, clip FROM lib WHERE from_frame = 10 AND to_frame = 300
UNION ALL SELECT rowid, 'level 2, frames 70..599', bvh, clip FROM lib WHERE level = 2 AND from_frame = 70;
INSERT INTO p SELECT 'a', g.id, g.part, q.frame, q.joint, q.x, q.y, q.z
FROM got g, motion_positions(motion_encode(g.bvh, '{"lossless":true}')) q;
INSERT INTO p SELECT 'b', g.id, g.part, q.frame, q.joint, q.x, q.y, q.z FROM got g, motion_positions(g.clip) q;
SELECT s.codec, g.part, f.matched AND f.d <= 0.5, g.bvh = motion_decode(g.clip)
FROM got g JOIN farthest f ON f.id = g.id AND f.part = g.part JOIN s ON s.rowid = g.id ORDER BY g.id, g.rowid;
