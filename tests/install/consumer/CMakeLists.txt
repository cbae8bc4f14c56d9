# A firmware team's own project using an installed hilbench (tests/install/test_install.py configures it
# against a `cmake --install` of this build): find_package, the client library, two scenarios as CTest tests.
cmake_minimum_required(VERSION 3.25)
project(hilbench_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(hilbench 0.1 REQUIRED)

add_executable(packet_roundtrip packet_roundtrip.cpp)
target_link_libraries(packet_roundtrip PRIVATE hilbench::client)

enable_testing()
add_test(NAME consumer.packet_roundtrip COMMAND packet_roundtrip)
hilbench_add_scenarios(scenarios PREFIX consumer. JOBS 2)
