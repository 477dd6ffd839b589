-- Errors say what and where; every statement runs (errors.stderr holds the messages).
.read fixtures/clips.sql
CREATE TEMP VIEW tiny AS SELECT m FROM motions WHERE name = 'tiny' AND codec = 'spblf_lossless';
.print bad streams
SELECT motion_frames(x'00112233');
SELECT motion_frames(substr(m, 1, 40)) FROM tiny;
SELECT motion_decode(substr(m, 1, length(m) - 3)) FROM tiny;
-- one byte changed: in the header (header checksum), then the last byte of the last chunk (chunk checksum)
SELECT motion_decode(substr(m, 1, 30) || CASE WHEN substr(m, 31, 1) = x'00' THEN x'01' ELSE x'00' END || substr(m, 32))
FROM tiny;
SELECT count(*) FROM motion_positions((SELECT substr(m, 1, length(m) - 1) ||
                                              CASE WHEN substr(m, -1) = x'00' THEN x'01' ELSE x'00' END FROM tiny));
SELECT count(*) FROM motion_trajectory((SELECT substr(m, 1, length(m) - 1) ||
                                               CASE WHEN substr(m, -1) = x'00' THEN x'01' ELSE x'00' END FROM tiny), 0);
SELECT motion_frames(42);
SELECT motion_decode(3.5);
.print bad ranges and levels
SELECT motion_decode(m, 5, 2) FROM tiny;
SELECT motion_decode(m, 0, 8) FROM tiny;
SELECT motion_decode(m, -1) FROM tiny;
SELECT motion_decode(m, 'a') FROM tiny;
SELECT motion_decode(m, 1.5) FROM tiny;
SELECT motion_decode(m, 0, 99999999999) FROM tiny;
SELECT count(*) FROM motion_channels((SELECT m FROM tiny), 7, 9);
SELECT count(*) FROM motion_positions((SELECT m FROM tiny), 0, 0, 4);
SELECT count(*) FROM motion_positions((SELECT m FROM tiny), 1, 3, 2);
SELECT motion_preview(m, 4) FROM tiny;
SELECT motion_preview(m, -1) FROM tiny;
SELECT quote(motion_preview(m, NULL)) FROM tiny;
.print bad joints and missing arguments
SELECT * FROM motion_trajectory((SELECT m FROM tiny), 'Nope');
SELECT * FROM motion_trajectory((SELECT m FROM tiny), 7);
SELECT * FROM motion_trajectory((SELECT m FROM tiny), 1.5);
SELECT * FROM motion_trajectory((SELECT m FROM tiny), NULL);
SELECT * FROM motion_trajectory((SELECT m FROM tiny));
SELECT * FROM motion_positions;
SELECT * FROM motion_joints(1, 2, 3);
.print bad BVH and options
SELECT motion_encode('HIERARCHY' || char(10) || 'ROOT Hips' || char(10) || '{ OFFSET 0 0 }');
SELECT motion_encode(1);
SELECT motion_encode(bvh, '{"codec":"nope"}') FROM clip WHERE name = 'tiny';
SELECT motion_encode(bvh, '{"step":0.1,"lossless":true}') FROM clip WHERE name = 'tiny';
SELECT motion_encode(bvh, '{"step":-1}') FROM clip WHERE name = 'tiny';
SELECT motion_encode(bvh, '{"segment":2.5}') FROM clip WHERE name = 'tiny';
SELECT motion_encode(bvh, '{"max_error":0.1,}') FROM clip WHERE name = 'tiny';
SELECT motion_encode(bvh, '{"steps":1}') FROM clip WHERE name = 'tiny';
SELECT motion_encode(bvh, '{"step":1,"step":2}') FROM clip WHERE name = 'tiny';
SELECT motion_encode(bvh, '[1]') FROM clip WHERE name = 'tiny';
SELECT motion_encode(bvh, '{"roi_frames":[[5,1]]}') FROM clip WHERE name = 'tiny';
SELECT motion_encode(bvh, '{"roi_joints":"Head"}') FROM clip WHERE name = 'tiny';
SELECT motion_encode(bvh, '{"codec":"spblf"') FROM clip WHERE name = 'tiny';
SELECT motion_encode(bvh, '{"codec":"sp\u0062lf","lossless":true} x') FROM clip WHERE name = 'tiny';
-- option errors name the key as the JSON does ("levels", never the command line's --levels)
SELECT motion_encode(bvh, '{"codec":"fkbc","levels":9}') FROM clip WHERE name = 'tiny';
SELECT motion_encode(bvh, '{"levels":3}') FROM clip WHERE name = 'tiny';
SELECT motion_encode(bvh, '{"codec":"fkbc","roi_joints":["Nope"]}') FROM clip WHERE name = 'tiny';
.print SQLITE_LIMIT_LENGTH: SQLITE_TOOBIG rather than a larger value
.limit length 900
SELECT length(motion_decode(m)) FROM tiny;
SELECT motion_frames(m) FROM tiny;
.print a level-0 preview (the stream itself) checks every chunk
SELECT motion_preview(substr(m, 1, length(m) - 1) || CASE WHEN substr(m, -1) = x'00' THEN x'01' ELSE x'00' END, 0)
FROM tiny;
SELECT motion_preview(substr(m, 1, length(m) - 1), 0) FROM tiny;
SELECT length(motion_preview(m || x'00', 0)) = length(m) FROM tiny;
.print done
