# The layering of the codec (docs/architecture.md, "Encoders and decoders").
find_program(MOTION_NM NAMES nm llvm-nm REQUIRED)
add_test(NAME architecture_decoders_reference_no_encoder
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py ${MOTION_NM}
                 $<TARGET_FILE:motion_decoders> $<TARGET_FILE:motion_encoders> $<TARGET_FILE:motion_codec_base>)
# A decoder source that includes an encoder header fails to build, for that reason.
add_test(NAME architecture_decoder_cannot_include_encoder
         COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -I${PROJECT_SOURCE_DIR}/codec/src
                 -I${PROJECT_SOURCE_DIR}/codec/include -isystem ${EIGEN3_INCLUDE_DIR}
                 ${CMAKE_CURRENT_SOURCE_DIR}/decoder_includes_encoder.cc)
set_tests_properties(architecture_decoder_cannot_include_encoder PROPERTIES
                     PASS_REGULAR_EXPRESSION "an encoder header is included from a decoder-side source")
set_tests_properties(architecture_decoders_reference_no_encoder architecture_decoder_cannot_include_encoder
                     PROPERTIES LABELS unit)
