-- Clips in a plain table, the motion in a BLOB column, and the questions the
-- SQL functions answer (docs/sql.md). From the repository root, after
-- `build/bin/motion demo` has written build/demo/*.bvh:
--
--   sqlite3 -cmd '.load build/lib/motion' clips.db < sql/examples/clips.sql
--
-- (For clips stored chunk by chunk, so that a range reads only its chunks,
-- see the motion_library virtual table.)
.mode box

-- The schema: deterministic functions may compute generated columns and checks.
CREATE TABLE IF NOT EXISTS clips(
  id INTEGER PRIMARY KEY,
  name TEXT UNIQUE NOT NULL,
  m BLOB NOT NULL CHECK (motion_frames(m) > 0),
  frames INTEGER GENERATED ALWAYS AS (motion_frames(m)) STORED,
  duration REAL GENERATED ALWAYS AS (motion_duration(m)) STORED,
  codec TEXT GENERATED ALWAYS AS (motion_codec(m)) VIRTUAL
);

-- Import: IKBP at the default error bound (0.1 % of the skeleton's height),
-- one clip losslessly.
INSERT OR REPLACE INTO clips(name, m) VALUES
  ('walk_cmu', motion_encode(readfile('build/demo/walk_cmu.bvh'))),
  ('dance_bandai', motion_encode(readfile('build/demo/dance_bandai.bvh'))),
  ('kick_bandai', motion_encode(readfile('build/demo/kick_bandai.bvh'))),
  ('walk_bandai', motion_encode(readfile('build/demo/walk_bandai.bvh'), '{"codec":"spblf","lossless":true}'));

-- Library statistics: clips, frames, time and bytes per codec.
SELECT codec, count(*) AS clips, sum(frames) AS frames, printf('%.1f s', sum(duration)) AS duration,
       sum(length(m)) AS bytes, printf('%.2f', 8.0 * sum(length(m)) / sum(frames * json_extract(motion_info(m), '$.channels')))
         AS bits_per_value
FROM clips GROUP BY codec;

-- One row per clip, from the header alone.
SELECT name, frames, printf('%.2f s', duration) AS duration, motion_joint_count(m) AS joints,
       json_extract(motion_info(m), '$.mode') AS mode, length(m) AS bytes
FROM clips ORDER BY duration DESC;

-- Clips longer than 10 s (none of the demo clips: the dance is exactly 10 s).
SELECT name, printf('%.1f s', duration) AS duration FROM clips WHERE duration > 10;

-- The hands' trajectories: every hand joint of every clip, its first second
-- summarised (path length and height range), straight from the stream.
WITH hands AS (
  SELECT c.name AS clip, j.name AS hand, t.frame, t.x, t.y, t.z,
         lag(t.x) OVER w AS px, lag(t.y) OVER w AS py, lag(t.z) OVER w AS pz
  FROM clips c, motion_joints(c.m) j, motion_trajectory(c.m, j.id, 0, min(c.frames, round(1 / motion_frame_time(c.m))) - 1) t
  WHERE j.name LIKE '%hand%' AND NOT j.is_end_site
  WINDOW w AS (PARTITION BY c.id, j.id ORDER BY t.frame))
SELECT clip, hand, count(*) AS frames,
       printf('%.1f', sum(sqrt((x - px) * (x - px) + (y - py) * (y - py) + (z - pz) * (z - pz)))) AS path,
       printf('%.1f .. %.1f', min(y), max(y)) AS height
FROM hands GROUP BY clip, hand ORDER BY clip, hand;

-- Previews: each clip at 1/8 of its frame rate, a stream every function takes.
CREATE TEMP TABLE previews AS SELECT name, motion_preview(m, 3) AS m FROM clips;
SELECT p.name, motion_frames(p.m) AS frames, printf('%.3f', motion_frame_time(p.m)) AS frame_time,
       length(p.m) AS bytes, length(c.m) AS full_bytes
FROM previews p JOIN clips c USING (name) ORDER BY p.name;

-- The root's height over the walk, from the preview: one row per 8th frame.
SELECT frame, printf('%.2f', y) AS root_height
FROM motion_positions((SELECT m FROM clips WHERE name = 'walk_cmu'), 0, 63, 3)
WHERE joint = (SELECT name FROM motion_joints((SELECT m FROM clips WHERE name = 'walk_cmu')) WHERE parent IS NULL);

-- A BVH file of frames 100..199 of a clip (0-based, inclusive).
SELECT length(motion_decode(m, 100, 199)) AS bvh_bytes FROM clips WHERE name = 'walk_cmu';
