# A project outside drillkit that finds the installed package and links its libraries.
cmake_minimum_required(VERSION 3.25)
project(drillkit_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(drillkit 0.1 REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE drillkit::pipeline)
