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
# No path to the source (or build) folder in the binaries, debug information included: file
# names are recorded relative to the source folder (tests/install_test.sh checks build/slung).
add_compile_options(-ffile-prefix-map=${CMAKE_CURRENT_SOURCE_DIR}/=)

# Data read at run time (slung/io/data_dir.hpp): the bundled scenarios and the report viewer,
# in share/slung beside the executable in the build tree (build/slung, build/share/slung) and
# in an installed prefix (P/bin/slung, P/share/slung). The lookup expects exactly this layout.
set(SLUNG_DATA_BUILD_DIR ${CMAKE_BINARY_DIR}/share/slung)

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
target_link_libraries(slung_io PUBLIC slung_scenario nlohmann_json::nlohmann_json fmt::fmt
                      Threads::Threads PRIVATE slung_warnings)

# Offline HTML report (slung report): run data injected into the viewer template (web/,
# bundled below into share/slung/report-template.html).
add_library(slung_report STATIC src/report/report.cpp)
target_include_directories(slung_report PUBLIC include)
target_link_libraries(slung_report PUBLIC nlohmann_json::nlohmann_json fmt::fmt
                      PRIVATE slung_warnings)

# The bundled scenarios, copied into the build tree's data folder.
file(GLOB SLUNG_SCENARIO_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/*.yaml)
set(SLUNG_SCENARIO_COPIES)
foreach(f IN LISTS SLUNG_SCENARIO_FILES)
  get_filename_component(name ${f} NAME)
  list(APPEND SLUNG_SCENARIO_COPIES ${SLUNG_DATA_BUILD_DIR}/scenarios/${name})
endforeach()
add_custom_command(
  OUTPUT ${SLUNG_SCENARIO_COPIES}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${SLUNG_DATA_BUILD_DIR}/scenarios
  COMMAND ${CMAKE_COMMAND} -E make_directory ${SLUNG_DATA_BUILD_DIR}/scenarios
  COMMAND ${CMAKE_COMMAND} -E copy ${SLUNG_SCENARIO_FILES} ${SLUNG_DATA_BUILD_DIR}/scenarios/
  DEPENDS ${SLUNG_SCENARIO_FILES}
  COMMENT "Copying the bundled scenarios to share/slung/scenarios"
  VERBATIM)
add_custom_target(slung_scenarios ALL DEPENDS ${SLUNG_SCENARIO_COPIES})

# The report viewer: web/ (three.js + uPlot from web/node_modules) bundled by web/build.mjs
# (esbuild) into one file. cmake/build_viewer.cmake runs `npm ci` first when web/node_modules is
# missing or older than web/package-lock.json.
find_program(SLUNG_NODE node)
find_program(SLUNG_NPM npm)
if(NOT SLUNG_NODE OR NOT SLUNG_NPM)
  message(FATAL_ERROR
    "slung: node and npm are needed to build the report viewer (web/) but were not found. "
    "Run `bash scripts/web.sh` (it installs nodejs, npm and the viewer's npm packages), or "
    "install nodejs and npm (Debian: apt-get install nodejs npm), then configure again.")
endif()
file(GLOB SLUNG_WEB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/src/*)
set(SLUNG_VIEWER ${SLUNG_DATA_BUILD_DIR}/report-template.html)
add_custom_command(
  OUTPUT ${SLUNG_VIEWER}
  COMMAND ${CMAKE_COMMAND} -DNODE=${SLUNG_NODE} -DNPM=${SLUNG_NPM}
          -DWEB_DIR=${CMAKE_CURRENT_SOURCE_DIR}/web -DOUT=${SLUNG_VIEWER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/build_viewer.cmake
  DEPENDS ${SLUNG_WEB_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/web/build.mjs
          ${CMAKE_CURRENT_SOURCE_DIR}/web/package.json
          ${CMAKE_CURRENT_SOURCE_DIR}/web/package-lock.json
          ${CMAKE_CURRENT_SOURCE_DIR}/cmake/build_viewer.cmake
  COMMENT "Bundling the report viewer (web/) into share/slung/report-template.html"
  VERBATIM)
add_custom_target(slung_viewer ALL DEPENDS ${SLUNG_VIEWER})

add_executable(slung apps/slung/main.cpp)
target_link_libraries(slung PRIVATE slung_io slung_report CLI11::CLI11 slung_warnings)
set_target_properties(slung PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# `cmake --build build --target slung` (scripts/quickstart.sh) also makes its data.
add_dependencies(slung slung_scenarios slung_viewer)

if(SLUNG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SLUNG_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
