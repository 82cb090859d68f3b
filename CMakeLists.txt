cmake_minimum_required(VERSION 3.20)
project(regolith VERSION 0.1.0 LANGUAGES C CXX)

# Built on its own, or inside another project (add_subdirectory): then only the library and the
# CLI, no tests, and the parent's build type and options are left alone.
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(REGOLITH_TOP_LEVEL ON)
else()
  set(REGOLITH_TOP_LEVEL OFF)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(REGOLITH_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(REGOLITH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(REGOLITH_NATIVE "Optimise for this machine's CPU (-march=native)" OFF)
option(REGOLITH_BUILD_TESTS "Build the GoogleTest suite" ${REGOLITH_TOP_LEVEL})
option(REGOLITH_SHARED "Build libregolith as a shared library (an installed one then finds its \
data relative to itself, wherever the tree was copied)" ON)
option(REGOLITH_FUZZ "Also build the libFuzzer targets of tests/fuzz (clang; with AddressSanitizer)" OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The flags apply to regolith's own targets only (a parent project keeps its own).
set(REGOLITH_COMPILE_OPTIONS -Wall -Wextra -Wpedantic)
set(REGOLITH_LINK_OPTIONS)
if(REGOLITH_SANITIZE)
  list(APPEND REGOLITH_COMPILE_OPTIONS -fsanitize=address,undefined -fno-omit-frame-pointer -g)
  list(APPEND REGOLITH_LINK_OPTIONS -fsanitize=address,undefined)
  add_compile_definitions(REGOLITH_SANITIZE_BUILD)
endif()
if(REGOLITH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "REGOLITH_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # coverage feedback from every object file; the fuzz targets link libFuzzer itself
  add_compile_options(-fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address)
endif()
# Math functions need not set errno, and floating-point operations may be evaluated
# speculatively (nothing here reads errno after a math call or traps on floating-point
# exceptions; NaN and infinity keep their IEEE meaning): GCC then inlines sqrt without its error
# path and turns the contact kernel's branches into selects (tests/bench/README.md, round 7).
list(APPEND REGOLITH_COMPILE_OPTIONS -fno-math-errno -fno-trapping-math)
if(REGOLITH_NATIVE)
  list(APPEND REGOLITH_COMPILE_OPTIONS -march=native)
endif()
if(REGOLITH_SHARED AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # Calls between the library's own functions are not routed through the PLT for interposition,
  # so that the shared library inlines as the static one does.
  list(APPEND REGOLITH_COMPILE_OPTIONS -fno-semantic-interposition)
endif()
add_compile_options(${REGOLITH_COMPILE_OPTIONS})
add_link_options(${REGOLITH_LINK_OPTIONS})

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
# Bullet (double precision) integrates the rigid bodies.
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
# zlib deflates the PNG pictures of `regolith render` (libhdf5-dev depends on zlib1g-dev).
find_package(ZLIB REQUIRED)

# --- the library -------------------------------------------------------------------------------
set(REGOLITH_SRC ${CMAKE_CURRENT_SOURCE_DIR}/src)
file(GLOB_RECURSE REGOLITH_LIB_SOURCES CONFIGURE_DEPENDS
     ${REGOLITH_SRC}/core/*.cpp ${REGOLITH_SRC}/model/*.cpp ${REGOLITH_SRC}/granular/*.cpp
     ${REGOLITH_SRC}/walls/*.cpp ${REGOLITH_SRC}/io/*.cpp ${REGOLITH_SRC}/rigid/*.cpp
     ${REGOLITH_SRC}/sim/*.cpp ${REGOLITH_SRC}/sensors/*.cpp ${REGOLITH_SRC}/view/*.cpp)
if(REGOLITH_SHARED)
  add_library(regolith_lib SHARED ${REGOLITH_LIB_SOURCES})
else()
  add_library(regolith_lib STATIC ${REGOLITH_LIB_SOURCES})
endif()
add_library(regolith::regolith ALIAS regolith_lib)
set_target_properties(regolith_lib PROPERTIES OUTPUT_NAME regolith EXPORT_NAME regolith
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})

# The public API: these headers (the list holds every header they include), installed under
# include/regolith/ with the layout of src/ (include <regolith/sim/setup.hpp>, or all of it with
# <regolith/regolith.hpp>). Headers include each other by paths relative to themselves, so they
# work from src/, from the install tree and through the build tree's forwarding headers alike;
# the test packaging.install_and_find_package checks that every include of an installed header
# is installed beside it.
set(REGOLITH_PUBLIC_HEADERS
    regolith.hpp
    core/error.hpp core/profile.hpp core/state_archive.hpp core/types.hpp core/version.hpp
    core/work_ranges.hpp
    granular/bed.hpp granular/contact_law.hpp granular/material.hpp
    granular/neighbour_list.hpp granular/pair_geometry.hpp granular/particles.hpp
    io/checkpoint.hpp io/data_dir.hpp io/run_output.hpp io/run_summary.hpp io/scenario_reader.hpp
    model/scenario.hpp
    rigid/rigid_bodies.hpp rigid/thrusters.hpp
    sensors/imu.hpp
    sim/checkpoint_state.hpp sim/scenario_fingerprint.hpp sim/force_passes.hpp sim/recorders.hpp sim/setup.hpp
    sim/bounce.hpp sim/floor_contact.hpp sim/thread_governor.hpp
    sim/simulation.hpp sim/timestep.hpp sim/touchdown.hpp sim/touchdown_record.hpp
    walls/mesh.hpp walls/mesh_contact.hpp walls/mesh_grid.hpp walls/wall.hpp
    walls/wall_contacts.hpp walls/wall_groups.hpp)
# In the build tree (a parent project's add_subdirectory), <regolith/X> is a header that
# includes src/X.
set(REGOLITH_FORWARD_DIR ${CMAKE_CURRENT_BINARY_DIR}/include)
foreach(h ${REGOLITH_PUBLIC_HEADERS})
  file(CONFIGURE OUTPUT ${REGOLITH_FORWARD_DIR}/regolith/${h}
       CONTENT "// Generated by regolith's CMakeLists.txt: the build tree's <regolith/${h}>.\n#pragma once\n#include \"${REGOLITH_SRC}/${h}\"\n")
  get_filename_component(dir ${h} DIRECTORY)
  install(FILES ${REGOLITH_SRC}/${h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/regolith/${dir}
          COMPONENT development)
endforeach()

target_include_directories(regolith_lib
  PUBLIC $<BUILD_INTERFACE:${REGOLITH_FORWARD_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${REGOLITH_SRC} ${HDF5_INCLUDE_DIRS})
# The public headers need Eigen only; OpenMP, HDF5, toml++ and Bullet are the library's own
# business (a static library still brings them to the final link).
target_link_libraries(regolith_lib
  PUBLIC Eigen3::Eigen
  PRIVATE OpenMP::OpenMP_CXX ${HDF5_C_LIBRARIES} tomlplusplus::tomlplusplus PkgConfig::BULLET
          ZLIB::ZLIB ${CMAKE_DL_LIBS})
if(REGOLITH_TOP_LEVEL)
  # regolith's own tests and tools reach the internal headers ("io/toml_reader.hpp"), what they
  # include, and the source tree (REGOLITH_SOURCE_DIR); a parent project and an installed
  # package see only <regolith/...>.
  target_include_directories(regolith_lib PUBLIC $<BUILD_INTERFACE:${REGOLITH_SRC}>
                                                 $<BUILD_INTERFACE:${HDF5_INCLUDE_DIRS}>)
  target_compile_definitions(regolith_lib INTERFACE
                             $<BUILD_INTERFACE:REGOLITH_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}">)
  target_link_libraries(regolith_lib PUBLIC $<BUILD_INTERFACE:OpenMP::OpenMP_CXX>
                        $<BUILD_INTERFACE:${HDF5_C_LIBRARIES}>
                        $<BUILD_INTERFACE:tomlplusplus::tomlplusplus>
                        $<BUILD_INTERFACE:PkgConfig::BULLET>)
endif()

# Where the library finds its data (src/io/data_dir.hpp): from the folder of the file holding
# its code (the shared library in lib/, or an executable in bin/ linked with the static one) to
# share/regolith, so that an installed tree can be moved; the configured prefix's share/regolith;
# and, from the build tree, the source tree.
set(REGOLITH_DATA_DESTINATION ${CMAKE_INSTALL_DATADIR}/regolith)
if(REGOLITH_SHARED)
  set(code_dir ${CMAKE_INSTALL_LIBDIR})
else()
  set(code_dir ${CMAKE_INSTALL_BINDIR})
endif()
file(RELATIVE_PATH REGOLITH_CODE_TO_DATA_DIR ${CMAKE_INSTALL_PREFIX}/${code_dir}
     ${CMAKE_INSTALL_PREFIX}/${REGOLITH_DATA_DESTINATION})
# The paths are given to data_dir.cpp alone, so that the other files compile the same in every
# checkout (and ccache shares them).
target_compile_definitions(regolith_lib PRIVATE REGOLITH_VERSION="${PROJECT_VERSION}")
set(data_dir_definitions
    REGOLITH_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    REGOLITH_BINARY_DIR="${CMAKE_BINARY_DIR}"
    REGOLITH_CODE_TO_DATA_DIR="${REGOLITH_CODE_TO_DATA_DIR}"
    REGOLITH_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/regolith")
set_source_files_properties(${REGOLITH_SRC}/io/data_dir.cpp PROPERTIES
                            COMPILE_DEFINITIONS "${data_dir_definitions}")

# --- the CLI -----------------------------------------------------------------------------------
file(GLOB REGOLITH_APP_SOURCES CONFIGURE_DEPENDS ${REGOLITH_SRC}/app/*.cpp)
add_executable(regolith ${REGOLITH_APP_SOURCES})
target_include_directories(regolith PRIVATE ${REGOLITH_SRC})
target_link_libraries(regolith PRIVATE regolith_lib CLI11::CLI11)
file(RELATIVE_PATH bin_to_lib ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
set_target_properties(regolith PROPERTIES INSTALL_RPATH "$ORIGIN/${bin_to_lib}")

# --- install: library, headers, CLI, data, CMake package -----------------------------------------
install(TARGETS regolith_lib EXPORT regolith-targets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS regolith RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
install(DIRECTORY assets geometry scenarios DESTINATION ${REGOLITH_DATA_DESTINATION}
        COMPONENT runtime)
set(REGOLITH_CMAKE_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/regolith)
install(EXPORT regolith-targets NAMESPACE regolith:: FILE regolith-targets.cmake
        DESTINATION ${REGOLITH_CMAKE_DESTINATION} COMPONENT development)
configure_package_config_file(cmake/regolith-config.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/regolith-config.cmake
                              INSTALL_DESTINATION ${REGOLITH_CMAKE_DESTINATION}
                              PATH_VARS REGOLITH_DATA_DESTINATION CMAKE_INSTALL_BINDIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/regolith-config-version.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/regolith-config.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/regolith-config-version.cmake
        DESTINATION ${REGOLITH_CMAKE_DESTINATION} COMPONENT development)

# --- tests -------------------------------------------------------------------------------------
if(REGOLITH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  file(GLOB REGOLITH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/unit/*.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/tests/physics/*.cpp)
  add_executable(regolith_tests ${REGOLITH_TEST_SOURCES})
  target_link_libraries(regolith_tests PRIVATE regolith_lib GTest::gtest GTest::gtest_main)
  include(GoogleTest)
  # (threads waiting at a barrier spin only briefly, as `regolith` has them do: src/app/main.cpp;
  # libgomp's long default spin makes 2-thread tests crawl beside other tests)
  gtest_discover_tests(regolith_tests DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS "unit" ENVIRONMENT "GOMP_SPINCOUNT=1000")
  # tools/make_body_assets.py: its integrals against closed forms, its files against the presets
  add_test(NAME tools.make_body_assets
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/unit/test_make_body_assets.py
                   ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/make_body_assets)
  set_tests_properties(tools.make_body_assets PROPERTIES LABELS "unit")
  # tools/plot_lander.py on run files the test writes: the bounce table against the eCORs
  # written, the figures' data, exit 2 without a bounce probe or the body
  add_test(NAME tools.plot_lander
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/unit/test_plot_lander.py
                   ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/plot_lander)
  set_tests_properties(tools.plot_lander PROPERTIES LABELS "unit")
  # The CLI's own checks: bad input must exit non-zero with the file, key and value named.
  add_subdirectory(tests/cli)
  # Looking at a run: pictures, plots, the docs' Python example, ParaView (tests/view/).
  add_subdirectory(tests/view)
  # Install, find_package and add_subdirectory from another project.
  add_subdirectory(tests/packaging)
  # Fuzz targets of the scenario and mesh readers: a replay in every build, libFuzzer on request.
  add_subdirectory(tests/fuzz)
endif()
