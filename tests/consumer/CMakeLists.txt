# A stand-alone project that uses the installed control core, as another team's would.
cmake_minimum_required(VERSION 3.20)
project(wam_consumer LANGUAGES CXX)
find_package(wam 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE wam::core)
