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
# One layer: a static library of `SOURCES` over the layers it `USES`;
# ENCODER_SIDE layers may include encoder headers.
function(motion_codec_layer name)
  cmake_parse_arguments(L "ENCODER_SIDE" "" "SOURCES;USES" ${ARGN})
  add_library(${name} STATIC ${L_SOURCES})
  target_include_directories(${name} PUBLIC include PRIVATE src)
  target_link_libraries(${name} PUBLIC ${L_USES} PRIVATE motion_warnings)
  if(L_ENCODER_SIDE)
    target_compile_definitions(${name} PRIVATE MOTION_ENCODER_SIDE)
  endif()
endfunction()

motion_codec_layer(motion_codec_base USES Eigen3::Eigen SOURCES
  src/core/status.cc
  src/core/version.cc
  src/core/work_budget.cc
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
  src/codecs/ikbp/ikbp_model_v2.cc
  src/codecs/ikbp/ikbp_jacobian.cc
  src/codecs/fkbc/fkbc_model.cc
  src/codecs/dwt/dwt_model.cc
  src/codecs/ibkf/ibkf_model.cc
)
target_link_libraries(motion_codec_base PRIVATE PkgConfig::ZSTD)

# Every stage and codec with two sides has `<prefix>_decoder.cc` and
# `<prefix>_encoder.cc`; a new codec adds its prefix here.
set(MOTION_TWO_SIDED entropy/rans channels/channel wavelet/band progressive/progressive
    codecs/spblf/spblf codecs/ikbp/ikbp codecs/fkbc/fkbc codecs/dwt/dwt codecs/ibkf/ibkf)
list(TRANSFORM MOTION_TWO_SIDED REPLACE "(.+)" "src/\\1_decoder.cc" OUTPUT_VARIABLE MOTION_DECODER_SOURCES)
list(TRANSFORM MOTION_TWO_SIDED REPLACE "(.+)" "src/\\1_encoder.cc" OUTPUT_VARIABLE MOTION_ENCODER_SOURCES)
motion_codec_layer(motion_decoders USES motion_codec_base SOURCES ${MOTION_DECODER_SOURCES})
motion_codec_layer(motion_encoders ENCODER_SIDE USES motion_codec_base SOURCES ${MOTION_ENCODER_SOURCES})

motion_codec_layer(motion_codec ENCODER_SIDE USES motion_encoders motion_decoders motion_codec_base SOURCES
  src/api/codec_table.cc
  src/api/encode_clip.cc
  src/api/decode_stream.cc
  src/api/print_precision.cc
  src/api/subsample.cc
  src/api/layer_errors.cc
  src/transcode/transcode.cc
  src/options/encode_option_table.cc
)

# What is installed (cmake/install.cmake, docs/install.md): the four layers' objects as
# one shared library, libmotion_codec.so (exporting what the public headers declare:
# motion/export.h), and as one static archive, build/dist/libmotion_codec.a. Neither is
# compiled again: both take the layers' position-independent objects.
set(MOTION_CODEC_OBJECTS $<TARGET_OBJECTS:motion_codec_base> $<TARGET_OBJECTS:motion_decoders>
    $<TARGET_OBJECTS:motion_encoders> $<TARGET_OBJECTS:motion_codec>)
foreach(kind SHARED STATIC)
  string(TOLOWER ${kind} suffix)
  add_library(motion_codec_${suffix} ${kind} ${MOTION_CODEC_OBJECTS})
  target_include_directories(motion_codec_${suffix} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(motion_codec_${suffix} PUBLIC Eigen3::Eigen PRIVATE PkgConfig::ZSTD)
  target_compile_features(motion_codec_${suffix} PUBLIC cxx_std_20)
  set_target_properties(motion_codec_${suffix} PROPERTIES OUTPUT_NAME motion_codec EXPORT_NAME codec_${suffix})
endforeach()
set_target_properties(motion_codec_shared PROPERTIES EXPORT_NAME codec VERSION ${PROJECT_VERSION}
                      SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
set_target_properties(motion_codec_static PROPERTIES ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/dist)
