-- OR across the output columns of the table-valued functions gives the rows of
-- the same query written with IN or UNION. SQLite plans each branch of such an
-- OR with that branch's terms alone; those plans are refused, not failed.
-- Each case stores the keys of its rows twice, form 'or' and form 'same' (the
-- IN or UNION query); the report gives per case: rows, rows only in the OR
-- form, rows only in the other ("N|0|0").
.read fixtures/clips.sql
.mode list
CREATE TEMP VIEW lossy AS SELECT m FROM motions WHERE name = 'long' AND codec = 'ikbp_max_error';
CREATE TEMP VIEW exact AS SELECT m FROM motions WHERE name = 'long' AND codec = 'spblf_lossless';
CREATE TEMP TABLE got(name TEXT, form TEXT, key TEXT);
-- motion_joints
INSERT INTO got SELECT 'joints: name OR name', 'or', id FROM motion_joints((SELECT m FROM lossy))
WHERE name = 'Head' OR name = 'Hips';
INSERT INTO got SELECT 'joints: name OR name', 'same', id FROM motion_joints((SELECT m FROM lossy))
WHERE name IN ('Head', 'Hips');
INSERT INTO got SELECT 'joints: name OR id', 'or', id FROM motion_joints((SELECT m FROM lossy))
WHERE name = 'Head' OR id = 4;
INSERT INTO got SELECT 'joints: name OR id', 'same', id FROM motion_joints((SELECT m FROM lossy)) WHERE name = 'Head'
UNION SELECT 'joints: name OR id', 'same', id FROM motion_joints((SELECT m FROM lossy)) WHERE id = 4;
INSERT INTO got SELECT 'joints: is_end_site OR parent', 'or', id FROM motion_joints((SELECT m FROM lossy))
WHERE is_end_site OR parent IS NULL;
INSERT INTO got SELECT 'joints: is_end_site OR parent', 'same', id FROM motion_joints((SELECT m FROM lossy))
WHERE is_end_site UNION SELECT 'joints: is_end_site OR parent', 'same', id FROM motion_joints((SELECT m FROM lossy))
WHERE parent IS NULL;
INSERT INTO got SELECT 'joints: a join', 'or', s.codec || ' ' || j.id FROM motions s, motion_joints(s.m) j
WHERE j.name = 'Head' OR j.name = 'Hips';
INSERT INTO got SELECT 'joints: a join', 'same', s.codec || ' ' || j.id FROM motions s, motion_joints(s.m) j
WHERE j.name IN ('Head', 'Hips');
-- motion_positions
INSERT INTO got SELECT 'positions: joint OR joint', 'or', frame || ' ' || joint || ' ' || x
FROM motion_positions((SELECT m FROM lossy)) WHERE joint = 'Head' OR joint = 'Hips';
INSERT INTO got SELECT 'positions: joint OR joint', 'same', frame || ' ' || joint || ' ' || x
FROM motion_positions((SELECT m FROM lossy)) WHERE joint IN ('Head', 'Hips');
INSERT INTO got SELECT 'positions: joint OR x, a level', 'or', frame || ' ' || joint
FROM motion_positions((SELECT m FROM exact), 10, 90, 2) WHERE joint = 'Head' OR x > 20;
INSERT INTO got SELECT 'positions: joint OR x, a level', 'same', frame || ' ' || joint
FROM motion_positions((SELECT m FROM exact), 10, 90, 2) WHERE joint = 'Head'
UNION SELECT 'positions: joint OR x, a level', 'same', frame || ' ' || joint
FROM motion_positions((SELECT m FROM exact), 10, 90, 2) WHERE x > 20;
INSERT INTO got SELECT 'positions: frame AND (joint OR y)', 'or', frame || ' ' || joint
FROM motion_positions((SELECT m FROM exact)) WHERE frame < 50 AND (joint = 'Head' OR y < 80);
INSERT INTO got SELECT 'positions: frame AND (joint OR y)', 'same', frame || ' ' || joint
FROM motion_positions((SELECT m FROM exact)) WHERE frame < 50 AND joint = 'Head'
UNION SELECT 'positions: frame AND (joint OR y)', 'same', frame || ' ' || joint
FROM motion_positions((SELECT m FROM exact)) WHERE frame < 50 AND y < 80;
-- motion_channels
INSERT INTO got SELECT 'channels: channel OR channel', 'or', frame || ' ' || joint || ' ' || channel
FROM motion_channels((SELECT m FROM lossy)) WHERE channel = 'Xrotation' OR channel = 'Yposition';
INSERT INTO got SELECT 'channels: channel OR channel', 'same', frame || ' ' || joint || ' ' || channel
FROM motion_channels((SELECT m FROM lossy)) WHERE channel IN ('Xrotation', 'Yposition');
INSERT INTO got SELECT 'channels: joint OR channel', 'or', frame || ' ' || joint || ' ' || channel
FROM motion_channels((SELECT m FROM exact), 5, 30) WHERE joint = 'Hips' OR channel = 'Zrotation';
INSERT INTO got SELECT 'channels: joint OR channel', 'same', frame || ' ' || joint || ' ' || channel
FROM motion_channels((SELECT m FROM exact), 5, 30) WHERE joint = 'Hips'
UNION SELECT 'channels: joint OR channel', 'same', frame || ' ' || joint || ' ' || channel
FROM motion_channels((SELECT m FROM exact), 5, 30) WHERE channel = 'Zrotation';
-- motion_trajectory
INSERT INTO got SELECT 'trajectory: x OR y', 'or', frame FROM motion_trajectory((SELECT m FROM lossy), 'Head')
WHERE x > 100 OR y > 109.9;
INSERT INTO got SELECT 'trajectory: x OR y', 'same', frame FROM motion_trajectory((SELECT m FROM lossy), 'Head')
WHERE x > 100 UNION SELECT 'trajectory: x OR y', 'same', frame FROM motion_trajectory((SELECT m FROM lossy), 'Head')
WHERE y > 109.9;
INSERT INTO got SELECT 'trajectory: frame OR z OR time', 'or', frame
FROM motion_trajectory((SELECT m FROM exact), 'LeftFoot', 100, 400) WHERE frame < 150 OR z < 0 OR time > 15;
INSERT INTO got SELECT 'trajectory: frame OR z OR time', 'same', frame
FROM motion_trajectory((SELECT m FROM exact), 'LeftFoot', 100, 400) WHERE frame < 150
UNION SELECT 'trajectory: frame OR z OR time', 'same', frame
FROM motion_trajectory((SELECT m FROM exact), 'LeftFoot', 100, 400) WHERE z < 0
UNION SELECT 'trajectory: frame OR z OR time', 'same', frame
FROM motion_trajectory((SELECT m FROM exact), 'LeftFoot', 100, 400) WHERE time > 15;
-- an OR over an argument column: each joint's rows
INSERT INTO got SELECT 'trajectory: joint OR joint', 'or', joint || ' ' || frame FROM motion_trajectory
WHERE motion = (SELECT m FROM exact) AND (joint = 'Head' OR joint = 'Hips');
INSERT INTO got SELECT 'trajectory: joint OR joint', 'same', 'Head ' || frame
FROM motion_trajectory((SELECT m FROM exact), 'Head')
UNION ALL SELECT 'trajectory: joint OR joint', 'same', 'Hips ' || frame
FROM motion_trajectory((SELECT m FROM exact), 'Hips');
-- ORs of argument sets: SQLite runs each branch and drops rows an earlier branch gave,
-- by rowid, which the motion, the joint (trajectory) and the level (positions) are part of.
INSERT INTO got SELECT 'trajectory: (motion AND joint) OR (motion AND joint)', 'or', joint || ' ' || frame
FROM motion_trajectory WHERE (motion = (SELECT m FROM exact) AND joint = 'Head' AND frame < 300)
                          OR (motion = (SELECT m FROM exact) AND joint = 'Hips' AND frame >= 200);
INSERT INTO got SELECT 'trajectory: (motion AND joint) OR (motion AND joint)', 'same', 'Head ' || frame
FROM motion_trajectory((SELECT m FROM exact), 'Head') WHERE frame < 300
UNION ALL SELECT 'trajectory: (motion AND joint) OR (motion AND joint)', 'same', 'Hips ' || frame
FROM motion_trajectory((SELECT m FROM exact), 'Hips') WHERE frame >= 200;
INSERT INTO got SELECT 'positions: (motion AND level) OR (motion AND level)', 'or', level || ' ' || frame || ' ' || joint
FROM motion_positions WHERE (motion = (SELECT m FROM exact) AND level = 1) OR (motion = (SELECT m FROM exact) AND level = 2);
INSERT INTO got SELECT 'positions: (motion AND level) OR (motion AND level)', 'same', '1 ' || frame || ' ' || joint
FROM motion_positions((SELECT m FROM exact), NULL, NULL, 1)
UNION ALL SELECT 'positions: (motion AND level) OR (motion AND level)', 'same', '2 ' || frame || ' ' || joint
FROM motion_positions((SELECT m FROM exact), NULL, NULL, 2);
INSERT INTO got SELECT 'trajectory: (motion AND joint) OR (other motion AND joint)', 'or', length(motion) || ' ' || frame
FROM motion_trajectory WHERE (motion = (SELECT m FROM exact) AND joint = 'Head')
                          OR (motion = (SELECT m FROM lossy) AND joint = 'Head');
INSERT INTO got SELECT 'trajectory: (motion AND joint) OR (other motion AND joint)', 'same', length(m) || ' ' || frame
FROM exact, motion_trajectory(exact.m, 'Head')
UNION ALL SELECT 'trajectory: (motion AND joint) OR (other motion AND joint)', 'same', length(m) || ' ' || frame
FROM lossy, motion_trajectory(lossy.m, 'Head');
-- The same rows from two branches come once.
INSERT INTO got SELECT 'trajectory: overlapping branches', 'or', frame
FROM motion_trajectory WHERE (motion = (SELECT m FROM exact) AND joint = 'Head' AND from_frame = 0 AND to_frame = 99)
                          OR (motion = (SELECT m FROM exact) AND joint = 'Head' AND from_frame = 50 AND to_frame = 149);
INSERT INTO got SELECT 'trajectory: overlapping branches', 'same', frame
FROM motion_trajectory((SELECT m FROM exact), 'Head', 0, 149);
SELECT name, count(*) FILTER (WHERE form = 'or'),
       (SELECT count(*) FROM (SELECT key FROM got g WHERE g.name = c.name AND form = 'or'
                              EXCEPT SELECT key FROM got g WHERE g.name = c.name AND form = 'same')),
       (SELECT count(*) FROM (SELECT key FROM got g WHERE g.name = c.name AND form = 'same'
                              EXCEPT SELECT key FROM got g WHERE g.name = c.name AND form = 'or'))
FROM got c GROUP BY name ORDER BY min(rowid);
.print == a row's rowid is the same whatever range the arguments and the frame constraints leave
SELECT group_concat(rowid || ':' || frame, ' ') FROM motion_trajectory((SELECT m FROM exact), 'Head') WHERE frame BETWEEN 5 AND 7;
SELECT group_concat(rowid || ':' || frame, ' ') FROM motion_trajectory((SELECT m FROM exact), 'Head', 6, 7);
SELECT count(*) FROM motion_positions((SELECT m FROM exact), 10, 19) a
JOIN motion_positions((SELECT m FROM exact)) b ON a.rowid = b.rowid WHERE a.frame = b.frame AND a.joint = b.joint;
SELECT count(*) FROM motion_positions((SELECT m FROM exact), 8, 40, 3) a
JOIN motion_positions((SELECT m FROM exact), NULL, NULL, 3) b ON a.rowid = b.rowid
WHERE a.frame = b.frame AND a.joint = b.joint;
SELECT count(*) FROM motion_channels((SELECT m FROM exact), 10, 19) a
JOIN motion_channels((SELECT m FROM exact)) b ON a.rowid = b.rowid
WHERE a.frame = b.frame AND a.joint = b.joint AND a.channel = b.channel;
