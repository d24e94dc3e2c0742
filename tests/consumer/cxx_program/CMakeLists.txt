# A C++ program built against an installed apmap with find_package (tests/consumer/run.sh).
cmake_minimum_required(VERSION 3.25)
project(apmap_cxx_consumer LANGUAGES CXX)
find_package(apmap 0.1 REQUIRED)
add_executable(cxx_consumer main.cc)
target_link_libraries(cxx_consumer PRIVATE apmap::locate)
