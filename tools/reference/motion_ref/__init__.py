"""motion_ref: a second, independent decoder of the sqlite-motion stream format v1.

Written from docs/format.md alone (see ../README.md and ../API.md).

Modules:
  container   -- prefix, header, skeleton section, chunk index, CRC-32C, FNV-1a
  range_coder -- the LZMA-style binary range decoder and bit models (format 5)
  residual    -- residual models, decode_residual, bucket (format 6)
  channels    -- the channel coder: SPBLF lossless and quantised (format 7)
  ibkf        -- IBKF lossy with PCHIP (format 12)
  fk          -- minimal forward kinematics (format 8), world positions
  codecs      -- registry: codec id -> decoders (part B adds entries)
  decode      -- high-level decode: values, level L, trajectories (format 13)
"""
