# The motion codec library. Public headers: include/motion/. Internals: src/.
#
# Four targets, one layer each (docs/architecture.md, "Encoders and decoders"):
#   motion_codec_base  what both sides share: stages, container, models
#   motion_decoders    the decoders; never sees an encoder header
#   motion_encoders    the encoders (MOTION_ENCODER_SIDE)
#   motion_codec       the public API over both: the codec table, encode_clip
#                      and its max-error search, decoding, previews
# An encoder header included from a decoder-side source fails to build
# (src/core/encoder_side.h); tests/architecture checks the objects' symbols.
add_library(motion_codec_base STATIC
  src/core/status.cc
  src/core/version.cc
  src/core/json_writer.cc
  src/bvh/bvh_reader.cc
  src/bvh/bvh_writer.cc
  src/bvh/position_rule.cc
  src/skeleton/skeleton.cc
  src/skeleton/kinematics.cc
  src/skeleton/euler_angles.cc
  src/skeleton/converted_angles.cc
  src/metrics/metrics.cc
  src/synth/synth_clips.cc
  src/stream/crc32c.cc
  src/stream/chunk_framing.cc
  src/stream/skeleton_blob.cc
  src/stream/stream_header.cc
  src/quant/decimal.cc
  src/quant/step_hierarchy.cc
  src/predict/ik_predictor.cc
  src/predict/rotation_predictor.cc
  src/interpolate/pchip.cc
  src/wavelet/cdf97.cc
  src/wavelet/band_model.cc
  src/channels/channel_model.cc
  src/channels/channel_params.cc
  src/tracks/track_model.cc
  src/tracks/decoded_place.cc
  src/tracks/fk_compensation.cc
  src/progressive/progressive_layout.cc
  src/codecs/ikbp/ikbp_model.cc
  src/codecs/ikbp/ikbp_loop.cc
  src/codecs/fkbc/fkbc_model.cc
  src/codecs/dwt/dwt_model.cc
  src/codecs/ibkf/ibkf_model.cc
  src/codecs/info_json.cc
)
target_include_directories(motion_codec_base PUBLIC include PRIVATE src)
target_link_libraries(motion_codec_base PUBLIC Eigen3::Eigen PRIVATE PkgConfig::ZSTD motion_warnings)

add_library(motion_decoders STATIC
  src/channels/channel_decoder.cc
  src/wavelet/band_decoder.cc
  src/progressive/progressive_decoder.cc
  src/codecs/spblf/spblf_decoder.cc
  src/codecs/ikbp/ikbp_decoder.cc
  src/codecs/fkbc/fkbc_decoder.cc
  src/codecs/dwt/dwt_decoder.cc
  src/codecs/ibkf/ibkf_decoder.cc
)
target_include_directories(motion_decoders PRIVATE src)
target_link_libraries(motion_decoders PUBLIC motion_codec_base PRIVATE motion_warnings)

add_library(motion_encoders STATIC
  src/channels/channel_encoder.cc
  src/wavelet/band_encoder.cc
  src/progressive/progressive_encoder.cc
  src/codecs/spblf/spblf_encoder.cc
  src/codecs/ikbp/ikbp_encoder.cc
  src/codecs/fkbc/fkbc_encoder.cc
  src/codecs/dwt/dwt_encoder.cc
  src/codecs/ibkf/ibkf_encoder.cc
)
target_include_directories(motion_encoders PRIVATE src)
target_compile_definitions(motion_encoders PRIVATE MOTION_ENCODER_SIDE)
target_link_libraries(motion_encoders PUBLIC motion_codec_base PRIVATE motion_warnings)

add_library(motion_codec STATIC
  src/api/codec_table.cc
  src/api/encode_clip.cc
  src/api/decode_stream.cc
  src/transcode/transcode.cc
)
target_include_directories(motion_codec PUBLIC include PRIVATE src)
target_compile_definitions(motion_codec PRIVATE MOTION_ENCODER_SIDE)
target_link_libraries(motion_codec PUBLIC motion_encoders motion_decoders motion_codec_base PRIVATE motion_warnings)
