# A user's project built against an installed slung (tests/install_test.sh).
cmake_minimum_required(VERSION 3.25)
project(slung_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(slung 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE slung::io slung::report)
