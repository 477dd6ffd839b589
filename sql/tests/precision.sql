-- motion_decode's precision (docs/sql.md): the stream's own by default, or the
-- optional 4th argument's decimals for every value.
.read fixtures/clips.sql
.mode list
.print == lossless streams print exactly (the source's 5 decimals, no rounding), and NULL is the default
WITH t(codec, name, text) AS (SELECT codec, name, motion_decode(m) FROM motions WHERE codec LIKE '%lossless')
SELECT codec, name, substr(text, instr(text, 'Frame Time: 0.04') + 17) GLOB '*.[0-9][0-9][0-9][0-9][0-9][0-9]*',
       substr(text, instr(text, 'Frame Time: 0.04') + 17) GLOB '*.[0-9][0-9][0-9][0-9][0-9][ ' || char(10) || ']*',
       text = (SELECT motion_decode(m, NULL, NULL, NULL) FROM motions n WHERE n.codec = t.codec AND n.name = t.name)
FROM t ORDER BY 1, 2;
.print == precision 2: values have 2 decimals at most, and some have 2
WITH t(codec, name, body) AS (
  SELECT codec, name, substr(motion_decode(m, NULL, NULL, 2), instr(motion_decode(m, NULL, NULL, 2), 'Frame Time: 0.04') + 17)
  FROM motions)
SELECT codec, name, body GLOB '*.[0-9][0-9][0-9]*', body GLOB '*.[0-9][0-9][ ' || char(10) || ']*' FROM t ORDER BY 1, 2;
.print == precision 0: whole numbers
SELECT codec, substr(motion_decode(m, 0, 0, 0), instr(motion_decode(m, 0, 0, 0), 'Frame Time: 0.04') + 17)
FROM motions WHERE name = 'tiny' ORDER BY 1;
.print == lossy streams by default: shorter than at 15 decimals, longer than at 0
SELECT codec, name, length(motion_decode(m)) < length(motion_decode(m, NULL, NULL, 15)),
       length(motion_decode(m)) > length(motion_decode(m, NULL, NULL, 0))
FROM motions WHERE codec NOT LIKE '%lossless' ORDER BY 1, 2;
.print == the library table's bvh column prints as motion_decode does
CREATE VIRTUAL TABLE lib USING motion_library(name TEXT, options='{"codec":"ikbp","max_error":0.05}');
INSERT INTO lib(name, motion) SELECT name, bvh FROM clip;
SELECT l.name, l.bvh = motion_decode(l.clip) FROM lib l ORDER BY 1;
.print == errors
SELECT motion_decode(m, 0, 0, 16) FROM motions WHERE name = 'tiny' AND codec = 'ikbp_max_error';
SELECT motion_decode(m, 0, 0, -1) FROM motions WHERE name = 'tiny' AND codec = 'ikbp_max_error';
SELECT motion_decode(m, 0, 0, 'two') FROM motions WHERE name = 'tiny' AND codec = 'ikbp_max_error';
.print done
