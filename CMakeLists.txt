cmake_minimum_required(VERSION 3.25)
project(sqlite_motion VERSION 0.1.0 LANGUAGES C CXX)

# Options ------------------------------------------------------------------
option(MOTION_WERROR "Treat warnings as errors" OFF)
option(MOTION_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(MOTION_BUILD_TESTS "Build the unit tests" ON)
option(MOTION_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(MOTION_FUZZ "Build the libFuzzer targets (fuzz/; clang only; docs/reliability.md)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Fixed output paths: build/bin/motion and build/lib/motion.so.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Warnings and floating point: strict, and never -ffast-math (encoders and
# decoders must agree bit for bit). -ffp-contract=off keeps g++ and clang from
# fusing multiply-adds differently.
add_library(motion_warnings INTERFACE)
target_compile_options(motion_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual
  -Wdouble-promotion -Wimplicit-fallthrough -Wformat=2
  # g++ 12 reports false -Wrestrict on std::string concatenation at -O3 (GCC bug 105329).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
  $<$<BOOL:${MOTION_WERROR}>:-Werror>)
add_compile_options(-ffp-contract=off -fno-fast-math)

if(MOTION_FUZZ)
  # Every target instrumented for coverage and checked by ASan + UBSan; the
  # fuzzers themselves link libFuzzer's main (fuzz/CMakeLists.txt).
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MOTION_FUZZ needs clang (CC=clang CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined,float-cast-overflow -fno-sanitize-recover=all
                      -fno-omit-frame-pointer
                      -fsanitize-coverage-ignorelist=${PROJECT_SOURCE_DIR}/fuzz/coverage_ignorelist.txt
                      -O1 -gline-tables-only)  # after the build type's flags: quicker to build, symbolised stacks
  add_link_options(-fsanitize=address,undefined)
elseif(MOTION_SANITIZE)
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Dependencies (Debian packages; nothing is downloaded) --------------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # nlohmann-json3-dev: motion_report (report/)

# Install directories (cmake/install.cmake), known before the targets that name them.
set(CMAKE_INSTALL_DOCDIR share/doc/sqlite-motion CACHE PATH "Documentation (DATAROOTDIR/doc/sqlite-motion)")
include(GNUInstallDirs)

add_subdirectory(codec)
add_subdirectory(report)
add_subdirectory(extension)
add_subdirectory(tools)
# cmake --install and cpack -G DEB (docs/install.md).
include(cmake/install.cmake)
include(cmake/package.cmake)
if(MOTION_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()

if(MOTION_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
  add_subdirectory(sql)
endif()
if(MOTION_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
