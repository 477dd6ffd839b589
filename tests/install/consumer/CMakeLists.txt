# Builds consumer.cc against an installed sqlite-motion with find_package(motion):
# consumer_shared (motion::codec) and consumer_static (motion::codec_static).
cmake_minimum_required(VERSION 3.25)
project(motion_consumer LANGUAGES CXX)
find_package(motion 0.1 REQUIRED)
add_executable(consumer_shared consumer.cc)
target_link_libraries(consumer_shared PRIVATE motion::codec)
add_executable(consumer_static consumer.cc)
target_link_libraries(consumer_static PRIVATE motion::codec_static)
