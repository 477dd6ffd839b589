-- The scalar functions on the fixture clips (fixtures/clips.sql).
.read fixtures/clips.sql
.mode list
.print == header functions
SELECT name, codec, motion_frames(m), motion_frame_time(m), printf('%.2f', motion_duration(m)),
       motion_joint_count(m), motion_codec(m)
FROM motions ORDER BY name, codec;
.print == motion_info: the JSON of `motion info`
SELECT json_extract(motion_info(m), '$.format', '$.codec', '$.frames', '$.joints', '$.channels', '$.segments',
                    '$.segment_frames', '$.mode', '$.position_channels')
FROM motions WHERE name = 'long' ORDER BY codec;
SELECT json_extract(motion_info(m), '$.step') FROM motions WHERE name = 'long' AND codec = 'spblf_step';
SELECT json_extract(motion_info(m), '$.max_error') FROM motions WHERE name = 'long' AND codec = 'ikbp_max_error';
SELECT json_extract(motion_info(m), '$.bytes') = length(m) FROM motions WHERE name = 'long';
.print == motion_info of BVH text
SELECT motion_info(bvh) FROM clip WHERE name = 'tiny';
.print == lossless round trip: values exact, text canonical
SELECT c.name, m.codec, motion_decode(motion_encode(motion_decode(m.m), '{"lossless":true}')) = motion_decode(m.m)
FROM clip c JOIN motions m USING (name) WHERE m.codec LIKE '%lossless' ORDER BY 1, 2;
-- Every decoded channel value against the clip's BVH text, value by value: each token of
-- the MOTION section printed back with the token's own decimals (the fixture's 18 channels).
WITH RECURSIVE
  cols(pos, joint, channel) AS (VALUES (0, 'Hips', 'Xposition'), (1, 'Hips', 'Yposition'), (2, 'Hips', 'Zposition'),
    (3, 'Hips', 'Zrotation'), (4, 'Hips', 'Xrotation'), (5, 'Hips', 'Yrotation'), (6, 'Spine', 'Zrotation'),
    (7, 'Spine', 'Xrotation'), (8, 'Spine', 'Yrotation'), (9, 'Head', 'Zrotation'), (10, 'Head', 'Xrotation'),
    (11, 'Head', 'Yrotation'), (12, 'LeftLeg', 'Zrotation'), (13, 'LeftLeg', 'Xrotation'), (14, 'LeftLeg', 'Yrotation'),
    (15, 'LeftFoot', 'Zrotation'), (16, 'LeftFoot', 'Xrotation'), (17, 'LeftFoot', 'Yrotation')),
  lines(name, frame, line, rest) AS (
    SELECT name, -1, NULL, substr(bvh, instr(bvh, 'Frame Time: 0.04') + 17) FROM clip
    UNION ALL
    SELECT name, frame + 1, substr(rest, 1, instr(rest, char(10)) - 1), substr(rest, instr(rest, char(10)) + 1)
    FROM lines WHERE instr(rest, char(10)) > 0),
  toks(name, frame, pos, tok, rest) AS (
    SELECT name, frame, -1, NULL, line || ' ' FROM lines WHERE frame >= 0
    UNION ALL
    SELECT name, frame, pos + 1, substr(rest, 1, instr(rest, ' ') - 1), substr(rest, instr(rest, ' ') + 1)
    FROM toks WHERE instr(rest, ' ') > 0)
SELECT m.codec, t.name, count(*), sum(printf('%.' || (CASE WHEN instr(t.tok, '.') > 0
                                                           THEN length(t.tok) - instr(t.tok, '.') ELSE 0 END) || 'f',
                                             c.value) <> t.tok)
FROM motions m JOIN toks t ON t.name = m.name AND t.pos >= 0 JOIN cols USING (pos)
     JOIN motion_channels(m.m) c ON c.frame = t.frame AND c.joint = cols.joint AND c.channel = cols.channel
WHERE m.codec LIKE '%lossless'
GROUP BY 1, 2 ORDER BY 1, 2;
SELECT count(*) FROM motions a, motions b
WHERE a.name = b.name AND a.codec = 'spblf_lossless' AND b.codec = 'ikbp_lossless'
  AND motion_decode(a.m) = motion_decode(b.m);
SELECT motion_decode(m) FROM motions WHERE name = 'tiny' AND codec = 'spblf_lossless';
.print == ranges (0-based, inclusive)
SELECT substr(motion_decode(m, 2, 3), instr(motion_decode(m, 2, 3), 'MOTION'))
FROM motions WHERE name = 'tiny' AND codec = 'spblf_lossless';
SELECT substr(motion_decode(m, 6), instr(motion_decode(m, 6), 'Frames:')) FROM motions
WHERE name = 'tiny' AND codec = 'spblf_lossless';
SELECT motion_decode(m, NULL, 0) = motion_decode(m, 0, 0) FROM motions WHERE name = 'tiny' AND codec = 'spblf_lossless';
SELECT motion_frames(motion_encode(motion_decode(m, 150, 449))) FROM motions WHERE name = 'long' AND codec = 'spblf_step';
.print == previews: 1/2^level of the frame rate, usable everywhere
SELECT codec, level, motion_frames(p), printf('%.2f', motion_frame_time(p)), motion_codec(p),
       printf('%.2f', motion_duration(p))
FROM (SELECT codec, level, motion_preview(m, level) AS p
      FROM motions, (SELECT 0 AS level UNION ALL SELECT 1 UNION ALL SELECT 3 UNION ALL SELECT 9)
      WHERE name = 'long')
ORDER BY codec, level;
SELECT (SELECT group_concat(value) FROM motion_channels(motion_preview(m, 1), 2, 2))
     = (SELECT group_concat(value) FROM motion_channels(m, 4, 4))
FROM motions WHERE name = 'long' AND codec = 'spblf_lossless';
.print == encode options
WITH v(label, options) AS (VALUES ('default', NULL), ('empty', '{}'), ('spblf', '{"codec":"spblf"}'),
                                  ('step', ' { "step" : 0.5 , "segment" : 50 } '), ('lossless false', '{"lossless":false}'))
-- Max-error mode keeps the lossless stream when it is the smaller: either mode may show.
-- The default segment is 8 s of frames: 200 at this clip's 25 fps.
SELECT label, motion_codec(s),
       CASE WHEN json_extract(motion_info(s), '$.mode') IN ('max_error', 'lossless') THEN 'max_error or lossless'
            ELSE json_extract(motion_info(s), '$.mode') END,
       json_extract(motion_info(s), '$.segment_frames')
FROM (SELECT label, motion_encode((SELECT bvh FROM clip WHERE name = 'long'), options) AS s FROM v);
.print == NULL in, NULL out
SELECT quote(motion_encode(NULL)), quote(motion_decode(NULL)), quote(motion_preview(NULL, 1)), quote(motion_info(NULL)),
       quote(motion_frames(NULL)), quote(motion_codec(NULL));
-- The version the project declares (CMakeLists.txt: project(... VERSION x.y.z ...)), read here.
SELECT motion_version() = substr(v, 1, instr(v, ' ') - 1)
FROM (SELECT substr(t, instr(t, 'project(sqlite_motion VERSION ') + 30) AS v
      FROM (SELECT CAST(readfile('../../CMakeLists.txt') AS TEXT) AS t));
