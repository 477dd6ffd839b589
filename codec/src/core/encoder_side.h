// Internal: included first by every encoder-side header. Only the encoder
// targets (motion_encoders, motion_codec: codec/CMakeLists.txt) define
// MOTION_ENCODER_SIDE, so a decoder source that includes an encoder header
// fails to build (docs/architecture.md, "Encoders and decoders").
#pragma once

#ifndef MOTION_ENCODER_SIDE
#error "an encoder header is included from a decoder-side source (see docs/architecture.md)"
#endif
