"""motion_ref: a second, independent decoder of the sqlite-motion stream format, versions 1 and 2.

Written from docs/format.md alone (see ../README.md and ../API.md).

Modules:
  container   -- prefix, header, skeleton section, chunk index (and 15.1's key), CRC-32C, FNV-1a
  range_coder -- the LZMA-style binary range decoder and bit models (format 5)
  residual    -- residual models, decode_residual, bucket (format 6)
  rans        -- coder 1, static-table interleaved rANS (format 15.2)
  numeric     -- C round/llround, exp2(e/4), powers of ten, wrapping (format 0)
  libm        -- the C library's sin, cos, atan2, hypot, log2, sqrt, fabs (format 0)
  kinematics  -- vectors, matrices in the summation orders of format 0, forward kinematics (8)
  channels    -- the channel coder: SPBLF lossless and quantised (format 7)
  ibkf        -- IBKF lossy with PCHIP (format 12)
  converted   -- converted angles, Euler extraction (format 9)
  ikbp        -- IKBP lossy (format 10); ikbp_ik: the IK prediction (10.5);
                 ikbp_rev2: model revision 2 (10.7)
  wavelet, progressive -- CDF 9/7 and bands, FKBC and DWT lossy (format 11)
  codecs      -- registry: codec id -> decoders
  decoder     -- high-level decode: values, level L, trajectories (format 13)
"""
