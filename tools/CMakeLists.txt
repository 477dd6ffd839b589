# build/bin/motion: the command line. Uses only the codec's public API.
add_executable(motion
  motion/main.cc
  motion/cli.cc
  motion/cmd_info.cc
  motion/cmd_convert.cc
  motion/cmd_positions.cc
  motion/cmd_compare.cc
  motion/cmd_demo.cc
  motion/cmd_encode.cc
  motion/cmd_decode.cc
  motion/cmd_trajectory.cc
  motion/cmd_bench.cc
)
target_link_libraries(motion PRIVATE motion_codec motion_warnings Threads::Threads)
