-- The table-valued functions on the fixture clips (fixtures/clips.sql).
.read fixtures/clips.sql
.mode list
CREATE TEMP VIEW tiny AS SELECT m FROM motions WHERE name = 'tiny' AND codec = 'spblf_lossless';
CREATE TEMP VIEW long AS SELECT m FROM motions WHERE name = 'long' AND codec = 'spblf_lossless';
.print == motion_joints: every node, parents first; is_end_site hidden
.headers on
SELECT * FROM motion_joints((SELECT m FROM tiny));
SELECT id, name, is_end_site FROM motion_joints((SELECT m FROM tiny)) WHERE is_end_site;
.headers off
.print == motion_channels: values as stored
SELECT frame, joint, channel, value FROM motion_channels((SELECT m FROM tiny), 1, 1) LIMIT 8;
SELECT count(*), min(frame), max(frame) FROM motion_channels((SELECT m FROM long));
SELECT count(*), min(frame), max(frame) FROM motion_channels((SELECT m FROM long), 95, 305);
SELECT joint, channel, count(*), printf('%.2f', min(value)), printf('%.2f', max(value))
FROM motion_channels((SELECT m FROM long)) WHERE joint = 'Hips' GROUP BY joint, channel ORDER BY channel;
.print == motion_positions: forward kinematics of every node
SELECT frame, joint, printf('%.4f %.4f %.4f', x, y, z) FROM motion_positions((SELECT m FROM tiny), 0, 0);
SELECT frame, joint, printf('%.4f %.4f %.4f', x, y, z) FROM motion_positions((SELECT m FROM tiny), 5, 5)
WHERE joint IN ('Head_end', 'LeftFoot_end');
SELECT count(*), count(DISTINCT frame), min(frame), max(frame) FROM motion_positions((SELECT m FROM long));
.print == motion_positions at a level: frames k x 2^level, in the clip's numbering
SELECT group_concat(frame, ' ') FROM motion_positions((SELECT m FROM long), 95, 140, 3) WHERE joint = 'Hips';
SELECT group_concat(frame, ' ') FROM motion_positions((SELECT m FROM long), NULL, NULL, 6) WHERE joint = 'Head';
SELECT count(*) FROM motion_positions((SELECT m FROM long), 3, 10, 2) a
JOIN motion_positions((SELECT m FROM long), 3, 10) b USING (frame, joint)
WHERE a.x = b.x AND a.y = b.y AND a.z = b.z;
.print == motion_trajectory: by name or by id, equal to motion_positions
SELECT frame, printf('%.2f', time), printf('%.4f %.4f %.4f', x, y, z)
FROM motion_trajectory((SELECT m FROM tiny), 'LeftFoot_end', 2, 4);
SELECT count(*) FROM motion_trajectory((SELECT m FROM long), 'Head') a
JOIN motion_trajectory((SELECT m FROM long), 2) b USING (frame) WHERE a.x = b.x AND a.y = b.y AND a.z = b.z;
SELECT count(*) FROM motion_trajectory((SELECT m FROM long), 'LeftFoot', 90, 410) t
JOIN motion_positions((SELECT m FROM long), 90, 410) p ON p.frame = t.frame AND p.joint = 'LeftFoot'
WHERE p.x = t.x AND p.y = t.y AND p.z = t.z;
.print == lossy streams: tips from the stream, within the bound (0.05) of the exact positions
SELECT codec, j.name, count(*), max((t.x - e.x) * (t.x - e.x) + (t.y - e.y) * (t.y - e.y) + (t.z - e.z) * (t.z - e.z)) <= 0.05 * 0.05
FROM motions l, motion_joints(l.m) j, motion_trajectory(l.m, j.id) t,
     motion_positions((SELECT m FROM long)) e
WHERE l.name = 'long' AND l.codec = 'ikbp_max_error' AND (j.is_end_effector OR j.is_end_site)
  AND e.frame = t.frame AND e.joint = j.name
GROUP BY codec, j.name ORDER BY codec, j.name;
.print == arguments as hidden columns, in any order; joins bind them from other tables
SELECT count(*) FROM motion_positions WHERE to_frame = 9 AND motion = (SELECT m FROM long) AND from_frame = 5;
SELECT count(*) FROM motion_channels WHERE motion = (SELECT m FROM long) AND to_frame = 0;
SELECT count(*) FROM motion_trajectory WHERE joint = 'Head' AND motion = (SELECT m FROM long) AND from_frame = 590;
SELECT m.name, m.codec, count(*) FROM motions m, motion_joints(m.m) GROUP BY 1, 2 ORDER BY 1, 2;
SELECT motions.name, codec, j.name, t.frame FROM motions, motion_joints(m) j, motion_trajectory(m, j.id, 7) t
WHERE motions.name = 'tiny' AND codec = 'ikbp_lossless' AND j.parent IS NULL;
SELECT count(*) FROM (SELECT 0 AS a, 99 AS b UNION ALL SELECT 100, 199) r, motion_trajectory((SELECT m FROM long), 'Head', r.a, r.b);
SELECT frame, length(motion) > 0, joint, from_frame, to_frame FROM motion_trajectory((SELECT m FROM tiny), 'Head', 1, 2);
.print == ORDER BY frame keeps the stream order
SELECT group_concat(frame, ' ') FROM (SELECT frame FROM motion_trajectory((SELECT m FROM tiny), 0) ORDER BY frame);
SELECT group_concat(frame, ' ') FROM (SELECT frame FROM motion_trajectory((SELECT m FROM tiny), 0) ORDER BY frame DESC);
.print == NULL motion: no rows
SELECT count(*) FROM motion_positions(NULL);
SELECT count(*) FROM motion_trajectory(NULL, 'Head');
SELECT count(*) FROM motion_joints(NULL);
SELECT count(*) FROM motion_channels(NULL, 1, 2);
.print == WHERE on frame narrows the decoded range (and SQLite still checks each row)
SELECT count(*), min(frame), max(frame) FROM motion_trajectory((SELECT m FROM long), 'Head') WHERE frame BETWEEN 100 AND 199;
SELECT count(*), min(frame), max(frame) FROM motion_trajectory((SELECT m FROM long), 'Head') WHERE frame > 99.5 AND frame < 200.2;
SELECT count(*) FROM motion_trajectory((SELECT m FROM long), 'Head') WHERE frame = 7.5;
SELECT count(*), min(frame), max(frame) FROM motion_trajectory((SELECT m FROM long), 'Head', 150, 300) WHERE frame BETWEEN 100 AND 199;
SELECT count(*) FROM motion_trajectory((SELECT m FROM long), 'Head', 150, 300) WHERE frame < 10;
SELECT count(*), min(frame) FROM motion_trajectory((SELECT m FROM long), 'Head') WHERE frame >= '590';
SELECT count(*), min(frame), max(frame) FROM motion_positions((SELECT m FROM long), NULL, NULL, 3) WHERE frame BETWEEN 100 AND 199 AND joint = 'Head';
SELECT count(*) FROM motion_positions((SELECT m FROM long), NULL, NULL, 3) WHERE frame BETWEEN 101 AND 103;
SELECT count(*), min(frame), max(frame) FROM motion_channels((SELECT m FROM long)) WHERE frame >= 595 AND joint = 'Head';
SELECT count(*) FROM motion_channels((SELECT m FROM long)) WHERE frame > 1e30 OR frame < -1e30;
SELECT (SELECT count(*) FROM motion_channels((SELECT m FROM long)) WHERE frame BETWEEN 10 AND 12)
     = (SELECT count(*) FROM motion_channels((SELECT m FROM long), 10, 12));
