# The motion codec library. Public headers: include/motion/. Internals: src/.
add_library(motion_codec STATIC
  src/core/status.cc
  src/core/version.cc
  src/options/encode_option_table.cc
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
  src/stream/skeleton_blob.cc
  src/stream/stream_header.cc
  src/quant/decimal.cc
  src/codecs/channel_coding_shared.cc
  src/codecs/channel_encoder.cc
  src/codecs/channel_decoder.cc
  src/codecs/step_hierarchy.cc
  src/codecs/spblf.cc
  src/predict/ik_predictor.cc
  src/wavelet/cdf97.cc
  src/codecs/ikbp_shared.cc
  src/codecs/ikbp_encoder.cc
  src/codecs/ikbp_decoder.cc
  src/codecs/wavelet_tracks.cc
  src/codecs/progressive.cc
  src/codecs/fkbc_shared.cc
  src/codecs/fkbc_encoder.cc
  src/codecs/dwt.cc
  src/codecs/pchip.cc
  src/codecs/ibkf.cc
  src/codecs/codec_api.cc
  src/codecs/stream_decode.cc
)
target_include_directories(motion_codec PUBLIC include PRIVATE src)
target_link_libraries(motion_codec PUBLIC Eigen3::Eigen PRIVATE PkgConfig::ZSTD motion_warnings)
