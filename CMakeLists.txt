cmake_minimum_required(VERSION 3.25)
project(hilbench VERSION 0.1.0 LANGUAGES CXX)

# hilbench: a hardware-in-the-loop test bench that *is* a pendulum lab device.
# Every dependency comes from a Debian 12 package; hilbench.sh installs them.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(HILBENCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# libFuzzer harnesses (tests/fuzz, one per input surface): clang only, in the sanitizer tree. Every object
# is compiled with libFuzzer's coverage instrumentation (-fsanitize=fuzzer-no-link) so a harness sees the
# edges of the real code it drives; only the harnesses link libFuzzer's main (-fsanitize=fuzzer). The tests
# of the same tree run instrumented too: the CI builds one sanitizer tree, not two.
option(HILBENCH_FUZZ "Build the libFuzzer harnesses (needs clang and HILBENCH_SANITIZE)" OFF)
option(HILBENCH_WERROR "Treat warnings as errors" ON)
# Unity (jumbo) builds: each target's sources are compiled in batches, one compiler run per batch. Most of
# a file's compile time is spent instantiating and optimising the same nlohmann-json, Boost.Asio and Eigen
# templates as its neighbours; a batch does that once (measured: 6 server files in 46 s together, 104 s
# apart). Sources must therefore not collide at file scope (no two files with the same anonymous-namespace
# name in one target). OFF for the quickest edit-compile cycle on a single file.
option(HILBENCH_UNITY "Compile sources in unity batches (faster full builds)" ON)
set(HILBENCH_UNITY_BATCH_SIZE 8 CACHE STRING "Sources per unity batch")
option(HILBENCH_BENCHMARKS "Build the benchmark programs (build/tests/bench_*)" ON)
# RelWithDebInfo's -g writes full debug information (types, variables): a quarter of a server file's compile
# time here (a unity batch of server/: 12.4 s of CPU with -g, 9.5 s with -g1) and most of the 170 MB binary.
# Line tables (-g1) are what backtraces, sanitizer reports and perf need; configure with
# -DHILBENCH_FULL_DEBUG_INFO=ON (or a Debug build) to step through hilbench itself in gdb with its variables.
option(HILBENCH_FULL_DEBUG_INFO "RelWithDebInfo with full -g instead of line tables (-g1)" OFF)
if(HILBENCH_UNITY)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE ${HILBENCH_UNITY_BATCH_SIZE})
endif()

# LLVM's lld links a test executable in a quarter of the time of GNU ld (0.8 s against 3.6 s here, and the
# build links some twenty); hilbench.sh installs it, and without it the default linker is used.
include(CheckLinkerFlag)
check_linker_flag(CXX "-fuse-ld=lld" HILBENCH_HAVE_LLD)
if(HILBENCH_HAVE_LLD)
  add_link_options(-fuse-ld=lld)
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
if(NOT HILBENCH_FULL_DEBUG_INFO)
  # After CMAKE_CXX_FLAGS_RELWITHDEBINFO's -g on the command line, so this level wins (GCC and clang).
  add_compile_options($<$<CONFIG:RelWithDebInfo>:-g1>)
endif()
if(HILBENCH_WERROR)
  add_compile_options(-Werror)
endif()
if(HILBENCH_SANITIZE)
  # -O1 -g1: what the ASan documentation recommends (reasonable speed, exact reports) and half the compile
  # time of -O2 -g; line tables are all a sanitizer report needs to name file:line.
  add_compile_options(-O1 -g1 -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # GCC 12's -Wmaybe-uninitialized is unreliable under ASan's instrumentation (GCC documents sanitizer
  # false positives): it fires inside libstdc++'s <regex> and Boost.Beast's HTTP parser, never in our code.
  # The normal build keeps it as an error; the sanitizer build checks memory at run time instead.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  add_link_options(-fsanitize=address,undefined)
  # One name for "built with ASan" whatever the compiler: GCC defines __SANITIZE_ADDRESS__, clang 14 only
  # answers __has_feature(address_sanitizer), and code that asked GCC's question alone silently took the
  # uninstrumented branch under clang (libsimavr's leak suppression, for one).
  add_compile_definitions(HILBENCH_ASAN=1)
endif()
if(HILBENCH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HILBENCH_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++): libFuzzer is part of LLVM")
  endif()
  if(NOT HILBENCH_SANITIZE)
    message(FATAL_ERROR "HILBENCH_FUZZ needs HILBENCH_SANITIZE=ON: a fuzzer finds memory errors through ASan")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)

# Fixtures (plant presets, protocol layouts) are data read at run time. The build tree knows where the
# source tree keeps them; HILBENCH_FIXTURES overrides it for an installed or relocated binary.
set(HILBENCH_FIXTURES_DIR "${CMAKE_CURRENT_SOURCE_DIR}/fixtures")

add_subdirectory(core)
add_subdirectory(control_math)
add_subdirectory(plant)
add_subdirectory(protocol)
add_subdirectory(server)
add_subdirectory(clients/cpp)

# Installing (`cmake --install build --prefix P`, or the .deb from `cpack -G DEB`): the executable, the
# fixtures it reads (found beside it, core/fixtures_path.cpp), the C++ client and control-math libraries
# with their headers, and a CMake package: find_package(hilbench) in another build gives hilbench::client,
# hilbench::controllers and hilbench_add_scenarios() (clients/cmake/hilbenchConfig.cmake.in).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(HILBENCH_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/hilbench)
set(HILBENCH_INSTALL_FIXTURES ${CMAKE_INSTALL_DATADIR}/hilbench/fixtures)
install(TARGETS hilbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS hilbench_core hilbench_control_math hilbench_client EXPORT hilbenchTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY core/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hilbench/core FILES_MATCHING PATTERN "*.hpp")
install(DIRECTORY control_math/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hilbench/control_math FILES_MATCHING PATTERN "*.hpp")
install(DIRECTORY clients/cpp/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hilbench/client
        FILES_MATCHING PATTERN "*.hpp" PATTERN "examples" EXCLUDE)
install(DIRECTORY fixtures/ DESTINATION ${HILBENCH_INSTALL_FIXTURES})
install(EXPORT hilbenchTargets NAMESPACE hilbench:: DESTINATION ${HILBENCH_INSTALL_CMAKEDIR})
configure_package_config_file(clients/cmake/hilbenchConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/hilbenchConfig.cmake
                              INSTALL_DESTINATION ${HILBENCH_INSTALL_CMAKEDIR}
                              PATH_VARS CMAKE_INSTALL_BINDIR HILBENCH_INSTALL_FIXTURES)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hilbenchConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hilbenchConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/hilbenchConfigVersion.cmake
        DESTINATION ${HILBENCH_INSTALL_CMAKEDIR})

# `cpack -G DEB` in the build tree: a Debian package of the same files. Stripped (the RelWithDebInfo
# binary is 170 MB with its debug information); dependencies from dpkg-shlibdeps.
set(CPACK_PACKAGE_NAME hilbench)
set(CPACK_PACKAGE_VENDOR "hilbench")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "hardware-in-the-loop test bench that is a pendulum lab device")
set(CPACK_PACKAGE_CONTACT "hilbench maintainers <hilbench@localhost>")
set(CPACK_GENERATOR DEB)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_COMPRESSION_TYPE gzip)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
include(CPack)

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
