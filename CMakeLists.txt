cmake_minimum_required(VERSION 3.25)
project(slung VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SLUNG_WERROR "Treat warnings as errors" OFF)
option(SLUNG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SLUNG_BUILD_TESTS "Build the test suite" ON)
option(SLUNG_BUILD_BENCH "Build the Google Benchmark programs" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)

add_library(slung_warnings INTERFACE)
target_compile_options(slung_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion)
if(SLUNG_WERROR)
  target_compile_options(slung_warnings INTERFACE -Werror)
endif()
if(SLUNG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Numeric core: no I/O, no YAML, no printing.
# One folder per layer, mirroring include/slung/ (docs/architecture.md).
set(SLUNG_CORE_LAYERS math dynamics platform guidance control agent world sim)
set(SLUNG_CORE_SOURCES)
foreach(layer IN LISTS SLUNG_CORE_LAYERS)
  file(GLOB layer_sources CONFIGURE_DEPENDS src/${layer}/*.cpp)
  list(APPEND SLUNG_CORE_SOURCES ${layer_sources})
endforeach()
add_library(slung_core STATIC ${SLUNG_CORE_SOURCES})
target_include_directories(slung_core PUBLIC include)
target_link_libraries(slung_core PUBLIC Eigen3::Eigen PRIVATE slung_warnings)
# Lets tests forbid heap allocation inside the step loop (Eigen's malloc guard).
target_compile_definitions(slung_core PUBLIC EIGEN_RUNTIME_NO_MALLOC)

# Scenario files (YAML) -> plain configuration structs, with file:line errors.
file(GLOB SLUNG_SCENARIO_SOURCES CONFIGURE_DEPENDS src/scenario/*.cpp)
add_library(slung_scenario STATIC ${SLUNG_SCENARIO_SOURCES})
target_include_directories(slung_scenario PUBLIC include)
target_link_libraries(slung_scenario PUBLIC slung_core yaml-cpp fmt::fmt PRIVATE slung_warnings)

# Run output (log.csv, summary.json, scenario.yaml) and the run driver.
file(GLOB SLUNG_IO_SOURCES CONFIGURE_DEPENDS src/io/*.cpp)
find_package(Threads REQUIRED)
add_library(slung_io STATIC ${SLUNG_IO_SOURCES})
target_include_directories(slung_io PUBLIC include)
target_link_libraries(slung_io PUBLIC slung_scenario nlohmann_json::nlohmann_json fmt::fmt Threads::Threads
                      PRIVATE slung_warnings)
target_compile_definitions(slung_io PUBLIC SLUNG_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")

# Offline HTML report (slung report): run data injected into the viewer that scripts/web.sh
# bundles from web/ into one HTML file.
set(SLUNG_REPORT_TEMPLATE "${CMAKE_CURRENT_SOURCE_DIR}/web/dist/report-template.html" CACHE
    FILEPATH "Report viewer template (built by scripts/web.sh)")
add_library(slung_report STATIC src/report/report.cpp)
target_include_directories(slung_report PUBLIC include)
target_link_libraries(slung_report PUBLIC nlohmann_json::nlohmann_json fmt::fmt
                      PRIVATE slung_warnings)
target_compile_definitions(slung_report PRIVATE SLUNG_REPORT_TEMPLATE="${SLUNG_REPORT_TEMPLATE}")

add_executable(slung apps/slung/main.cpp)
target_link_libraries(slung PRIVATE slung_io slung_report CLI11::CLI11 slung_warnings)
set_target_properties(slung PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

if(SLUNG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SLUNG_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
