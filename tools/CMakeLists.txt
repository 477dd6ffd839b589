# build/bin/motion: the command line. Uses only the codec's public API.
add_executable(motion
  motion/main.cc
  motion/cli.cc
  motion/cli_help.cc
  motion/cli_io.cc
  motion/cli_progress.cc
  motion/cli_interrupt.cc
  motion/cmd_info.cc
  motion/cmd_convert.cc
  motion/cmd_positions.cc
  motion/cmd_compare.cc
  motion/cmd_demo.cc
  motion/demo_library.cc
  motion/cmd_encode.cc
  motion/cmd_decode.cc
  motion/cmd_trajectory.cc
  motion/cmd_bench.cc
  motion/bench_plot.cc
  # The library commands (docs/library.md): SQLite with the extension loaded.
  motion/cmd_import.cc
  motion/cmd_ls.cc
  motion/cmd_export.cc
  motion/cmd_search.cc
  motion/cmd_nearest.cc
  motion/query_output.cc
  motion/library_db.cc
  motion/library_import.cc
  motion/library_progress.cc
  motion/library_counting_vfs.cc
  motion/bench_library.cc
  # A replicated library (docs/cluster.md): motion node (libdqlite) and the wire-protocol client.
  motion/cmd_node.cc
  motion/cluster_wire.cc
  motion/cluster_client.cc
  motion/library_sql.cc
  # Looking at motion (docs/viewer.md): filmstrip thumbnails (cairo).
  motion/cmd_thumbnail.cc
  motion/filmstrip.cc
  # motion serve (cpp-httplib): the library in a web browser, the page in motion/web/.
  motion/cmd_serve.cc
  motion/serve_api.cc
  motion/serve_static.cc
  motion/serve_compare.cc
  motion/serve_params.cc
  motion/serve_search.cc
  # motion bench query (issue 14): content queries against brute force.
  motion/bench_query.cc
)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)  # libcairo2-dev: motion thumbnail
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)  # libcpp-httplib-dev: motion serve
pkg_check_modules(DQLITE REQUIRED IMPORTED_TARGET dqlite)  # libdqlite-dev: motion node
target_link_libraries(motion PRIVATE motion_codec motion_report motion_warnings Threads::Threads PkgConfig::SQLITE3
                                     PkgConfig::CAIRO PkgConfig::HTTPLIB PkgConfig::DQLITE ${CMAKE_DL_LIBS} nlohmann_json::nlohmann_json)
target_compile_definitions(motion PRIVATE MOTION_WEB_DIR="${CMAKE_CURRENT_SOURCE_DIR}/motion/web")
# extension/shared/: what the CLI shares with the extension (the content hash).
target_include_directories(motion PRIVATE ${PROJECT_SOURCE_DIR}/extension)
# import and export load build/lib/motion.so.
add_dependencies(motion motion_extension)
# `motion bench plot` runs this script: build/share/motion/plot_rd.py.
configure_file(plot/plot_rd.py ${CMAKE_BINARY_DIR}/share/motion/plot_rd.py COPYONLY)
target_compile_definitions(motion PRIVATE MOTION_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot/plot_rd.py")
