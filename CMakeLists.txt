cmake_minimum_required(VERSION 3.20)
# C is enabled for PCL's VTK dependency, whose MPI target needs it (DESIGN.md build notes).
project(drift VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(DRIFT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DRIFT_BUILD_TESTS "Build the GoogleTest suites" ON)
option(DRIFT_BUILD_BENCH "Build the Google Benchmark programs" ON)
# The libFuzzer targets (fuzz/, clang only): everything is built with ASan + UBSan, so one
# sanitizer build serves the tests and the fuzzers; libFuzzer's coverage instrumentation is
# on the code the fuzzers feed only (drift_fuzz_coverage below).
option(DRIFT_FUZZ "Add the libFuzzer targets (needs clang; implies DRIFT_SANITIZE)" OFF)
option(DRIFT_TSAN "Build with ThreadSanitizer (scripts/build.sh tsan)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)  # a launcher given is kept (timing a build)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra)
# LLVM's linker, where there is one: it links the sanitizer executables in a quarter of the
# time GNU ld takes (README, the test command), and most of a warm rebuild is linking.
include(CheckLinkerFlag)
check_linker_flag(CXX -fuse-ld=lld DRIFT_HAVE_LLD)
if(DRIFT_HAVE_LLD)
  add_link_options(-fuse-ld=lld)
endif()
# Only the shared libraries a program uses are loaded when it starts (Debian's GCC does this
# by default, clang does not): PCL's and OpenCV's CMake targets name VTK, Qt, MPI and more,
# and the sanitizer build's programs loaded 142 libraries at every start instead of 83
# (0.20 s a start against 0.05 s; README, the test command).
add_link_options(LINKER:--as-needed)
if(DRIFT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DRIFT_FUZZ needs clang (CXX=clang++)")
  endif()
  set(DRIFT_SANITIZE ON)
endif()
# libFuzzer's coverage instrumentation, for a target whose code a fuzzer feeds: the engine's
# readers of outside input (drift_engine_inputs), the server library and the fuzz targets.
# Everywhere, it made the sanitizer suites 40 % slower (the planning code's every branch and
# comparison traced) for no fuzzer's gain (README, the test command).
function(drift_fuzz_coverage target)
  if(DRIFT_FUZZ)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()
if(DRIFT_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
  # TSan does not model atomic_thread_fence, which Asio's handler blocks use (GCC warns);
  # the scheduler's mutex already orders a handler after its post, and TSan sees that.
  add_compile_definitions(BOOST_ASIO_DISABLE_FENCED_BLOCK)
endif()
if(DRIFT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Position-dependent programs: the sanitizers' metadata of every global and type makes a
  # position-independent one carry 367,000 relocations, which the loader applies (and so
  # dirties those pages) at every start of every test process.
  add_link_options(-no-pie)
  # GCC 12 reports false -Wmaybe-uninitialized inside Boost.Beast's parser once the
  # sanitizers change its inlining (boost::optional in basic_parser::content_length).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  # Under ASan Eigen switches to its own aligned allocator, while the (uninstrumented) PCL
  # libraries use plain malloc: a cloud allocated inside PCL and freed here would not match.
  # glibc's malloc is 16-byte aligned on x86-64, which is what both need.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

# imgcodecs and ximgproc only for tests that hold ours to them (tests/CMakeLists.txt): the
# product reads and writes PNG with libpng (engine/grid/map_image.hpp).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs ximgproc)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)  # CRC-32 of the tiles of a tile directory
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# PCL's config pulls in VTK, whose VTK::mpi target needs MPI found first (DESIGN.md).
find_package(MPI COMPONENTS C)
find_package(PCL 1.10 REQUIRED COMPONENTS common io sample_consensus)

if(DRIFT_TSAN)
  # What TSan sets aside outside the project (see the file); linked into each TSan executable.
  add_library(drift_tsan_defaults OBJECT tests/support/tsan_defaults.cpp)
  target_link_libraries(drift_tsan_defaults PUBLIC opencv_core)
endif()

# What the test command's suites run, one target that each folder adds its programs to: the
# suites, the soak client, the fuzz targets (the binary comes with the server suites).
# scripts/test.sh builds it first; the benchmarks, which no test runs, after the release suite.
add_custom_target(drift_test_programs)

add_subdirectory(engine)
if(DRIFT_FUZZ)
  add_subdirectory(fuzz)
endif()
add_subdirectory(experiments)
add_subdirectory(server)

if(DRIFT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(DRIFT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
