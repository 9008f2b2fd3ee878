# A user's controller outside slung's tree, built against an installed slung:
#   cmake -S examples/custom_controller -B build-example -DCMAKE_PREFIX_PATH=P
#   cmake --build build-example
#   build-example/custom_controller ch3_step --out runs/pd
cmake_minimum_required(VERSION 3.25)
project(custom_controller LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(slung 0.1 REQUIRED)

# example_pd.cpp registers the controller at static initialisation: compile it into the
# executable itself (not a static library, whose unreferenced objects the linker would drop).
add_executable(custom_controller main.cpp example_pd.cpp)
target_link_libraries(custom_controller PRIVATE slung::io)
