# A C program built against an installed apmap with find_package (tests/consumer/run.sh).
cmake_minimum_required(VERSION 3.25)
project(apmap_c_consumer LANGUAGES C CXX)  # CXX: apmap::capi is C++ inside (its runtime)
find_package(apmap 0.1 REQUIRED)
add_executable(c_consumer main.c)
target_link_libraries(c_consumer PRIVATE apmap::capi m)
