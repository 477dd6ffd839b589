-- Quality layers (docs/format.md 15.3): motion_preview(m, level, layer) and
-- motion_positions(m, from, to, level, layer) on a layered FKBC stream of the
-- fixture's long clip; a layer beyond the last is full quality, a negative one
-- an error naming the argument.
.read fixtures/clips.sql
.mode list
CREATE TEMP TABLE s AS SELECT motion_encode(bvh, '{"codec":"fkbc","step":0.05,"levels":3,"segment":64,"layers":3,"layer_steps":[64,8,1]}') AS m
FROM clip WHERE name = 'long';
.print == motion_info: layers, their steps, bytes per [level][layer]
SELECT json_extract(motion_info(m), '$.layers'), json_extract(motion_info(m), '$.layer_steps'),
       json_array_length(json_extract(motion_info(m), '$.layer_bytes')),
       json_array_length(json_extract(motion_info(m), '$.layer_max_error[3]')) FROM s;
.print == a preview of fewer layers is smaller; beyond the last layer it is the full preview
SELECT length(motion_preview(m, 2, 0)) < length(motion_preview(m, 2, 1)),
       length(motion_preview(m, 2, 1)) < length(motion_preview(m, 2)),
       motion_preview(m, 2, 2) = motion_preview(m, 2), motion_preview(m, 2, 99) = motion_preview(m, 2),
       motion_preview(m, 2, NULL) = motion_preview(m, 2) FROM s;
.print == motion_preview(m, 0, 0) decodes as layer 0 of the full-rate decode
SELECT count(*) FROM motion_positions((SELECT motion_preview(m, 0, 0) FROM s)) AS p
JOIN motion_positions((SELECT m FROM s), NULL, NULL, 0, 0) AS q USING (frame, joint)
WHERE p.x = q.x AND p.y = q.y AND p.z = q.z;
SELECT count(*) FROM motion_positions((SELECT m FROM s));
.print == motion_positions at a level and layer: the level's frames, other values than full quality
SELECT count(*), min(frame), max(frame) FROM motion_positions((SELECT m FROM s), NULL, NULL, 3, 0);
SELECT count(*) FROM motion_positions((SELECT m FROM s), NULL, NULL, 3, 0) AS a
JOIN motion_positions((SELECT m FROM s), NULL, NULL, 3) AS b USING (frame, joint) WHERE a.x <> b.x;
SELECT count(*) FROM motion_positions((SELECT m FROM s), NULL, NULL, 3, 7) AS a
JOIN motion_positions((SELECT m FROM s), NULL, NULL, 3) AS b USING (frame, joint) WHERE a.x <> b.x;
.print == a negative layer names the argument
SELECT motion_preview(m, 1, -1) FROM s;
SELECT count(*) FROM motion_positions((SELECT m FROM s), NULL, NULL, 1, -2);
.print == the library table's layer parameter: the preview of those layers; none given: full quality
CREATE VIRTUAL TABLE lib USING motion_library(name TEXT);
INSERT INTO lib(name, motion) SELECT 'long', m FROM s;
SELECT clip = (SELECT motion_preview(m, 3, 0) FROM s), layer FROM lib WHERE level = 3 AND layer = 0;
SELECT clip = (SELECT motion_preview(m, 3) FROM s), layer IS NULL FROM lib WHERE level = 3;
SELECT bvh = (SELECT motion_decode(motion_preview(m, 1, 1)) FROM s) FROM lib WHERE level = 1 AND layer = 1;
SELECT count(*) FROM lib WHERE level = 3 AND layer = -1;
.print == trajectory at a layer: forward kinematics of that layer's decode; full quality beyond the last or without one
SELECT count(*), sum(abs(json_extract(t.value, '$[0]') - p.x) + abs(json_extract(t.value, '$[1]') - p.y) +
                     abs(json_extract(t.value, '$[2]') - p.z) < 1e-9)
FROM json_each((SELECT trajectory FROM lib WHERE joint = 3 AND layer = 0)) AS t
JOIN motion_positions((SELECT m FROM s), NULL, NULL, 0, 0) AS p ON p.frame = t.key
WHERE p.joint = (SELECT name FROM motion_joints((SELECT m FROM s)) LIMIT 1 OFFSET 3);
SELECT (SELECT trajectory FROM lib WHERE joint = 3 AND layer = 0) <> (SELECT trajectory FROM lib WHERE joint = 3),
       (SELECT trajectory FROM lib WHERE joint = 3 AND layer = 2) = (SELECT trajectory FROM lib WHERE joint = 3),
       (SELECT trajectory FROM lib WHERE joint = 3 AND layer = 1 AND from_frame = 5 AND to_frame = 9) =
       (SELECT json_group_array(json(v.value)) FROM json_each((SELECT trajectory FROM lib WHERE joint = 3 AND layer = 1)) AS v
        WHERE v.key BETWEEN 5 AND 9);
