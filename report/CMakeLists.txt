# motion_report: the JSON the tools and the extension write and read, on
# nlohmann-json: the reports (motion info, motion_info(), encode, compare,
# import), and the encode options as JSON (motion_encode's options, the
# library table's options='{...}'). Public headers: include/motion/.
add_library(motion_report STATIC
  src/json_writer.cc
  src/info_json.cc
  src/encode_options_json.cc
)
target_include_directories(motion_report PUBLIC include)
target_link_libraries(motion_report PUBLIC motion_codec nlohmann_json::nlohmann_json PRIVATE motion_warnings)
