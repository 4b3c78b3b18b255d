cmake_minimum_required(VERSION 3.21)
project(musa VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(MUSA_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MUSA_ASSERTIONS "Keep assert() in optimised builds" OFF)
option(MUSA_FUZZ "Build the libFuzzer targets (clang)" OFF)
option(MUSA_PYTHON "Build the Python extension musa._musa (nanobind; pip install . sets it)" OFF)
option(MUSA_PCH "Precompile the headers most files include (nlohmann json, the standard library, GoogleTest) when clang compiles" ON)

find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(CLI11 REQUIRED)
# Debian installs OpenVDB's find module (not a package config) beside its library.
find_file(MUSA_FIND_OPENVDB FindOpenVDB.cmake
          PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB /usr/lib/cmake/OpenVDB /usr/local/lib/cmake/OpenVDB
          NO_DEFAULT_PATH)
if(MUSA_FIND_OPENVDB)
  get_filename_component(MUSA_OPENVDB_MODULES ${MUSA_FIND_OPENVDB} DIRECTORY)
  list(APPEND CMAKE_MODULE_PATH ${MUSA_OPENVDB_MODULES})
endif()
find_package(OpenVDB REQUIRED)
find_package(pugixml REQUIRED)
# tinygltf (glTF scenes): Debian's header, whose implementation src/loader/tiny_gltf.cpp
# compiles (so that the sanitizers and the fuzzer see it).
find_path(MUSA_TINYGLTF_INCLUDE tiny_gltf.h REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# cpp-httplib (the browser preview): Debian builds it as a library, with these flags,
# which only the file that includes it needs.
pkg_check_modules(HTTPLIB REQUIRED cpp-httplib)

file(GLOB_RECURSE MUSA_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cpp)
add_library(musa_lib STATIC ${MUSA_SOURCES})
target_include_directories(musa_lib PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR})
target_compile_options(musa_lib PRIVATE -Wall -Wextra)
# GCC's generic x86-64 tuning clears small fixed-size structs (a hit record, ~160 bytes)
# with `rep stos`, whose start-up costs more than the clear itself: half the time of an
# area light's sample, in perf. Vector stores instead, up to 512 bytes.
include(CheckCXXCompilerFlag)
set(MUSA_MEMSET_STRATEGY "-mmemset-strategy=vector_loop:512:noalign,libcall:-1:noalign")
check_cxx_compiler_flag("${MUSA_MEMSET_STRATEGY}" MUSA_HAS_MEMSET_STRATEGY)
if(MUSA_HAS_MEMSET_STRATEGY)
  target_compile_options(musa_lib PRIVATE ${MUSA_MEMSET_STRATEGY})
endif()
target_compile_definitions(musa_lib PUBLIC MUSA_VERSION="${PROJECT_VERSION}")
if(MUSA_ASSERTIONS)
  target_compile_options(musa_lib PUBLIC -UNDEBUG)
endif()
target_link_libraries(musa_lib PUBLIC embree TBB::tbb nlohmann_json::nlohmann_json
                      OpenEXR::OpenEXR tinyobjloader::tinyobjloader PkgConfig::STB OpenVDB::openvdb pugixml::pugixml
                      ${HTTPLIB_LINK_LIBRARIES} ${CMAKE_DL_LIBS})
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/preview/preview_server.cpp PROPERTIES
                            COMPILE_OPTIONS "${HTTPLIB_CFLAGS}")
# Parsing nlohmann json and the standard library costs seconds of every file that reads a
# scene key; compiled once, it is shared by all of the library's files (and by the tests').
set(MUSA_PCH_HEADERS <algorithm> <cmath> <functional> <map> <memory> <optional> <set> <string> <vector>
    <nlohmann/json.hpp>)
# Clang only (the sanitizer tree): GCC 12 given these headers precompiled reports
# std::string's known -Warray-bounds false positives from inside the standard library.
if(MUSA_PCH AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  set(MUSA_PCH OFF)
endif()
if(MUSA_PCH)
  target_precompile_headers(musa_lib PRIVATE ${MUSA_PCH_HEADERS})
  # (its own flags: the precompiled header would not match them)
  set_source_files_properties(${CMAKE_SOURCE_DIR}/src/preview/preview_server.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
endif()

if(MUSA_PYTHON)
  set_target_properties(musa_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)
  # In a shared object, calls between musa's own functions would go through the PLT
  # (semantic interposition): with hidden symbols they are bound within the module (and the
  # ray counters' TLS model is set where they are declared, shapes/embree_scene.h).
  set_target_properties(musa_lib PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_compile_options(musa_lib PRIVATE -fno-semantic-interposition)
  # Except the OpenVDB reader: OpenVDB's headers define template statics (a tree's type
  # name) that libopenvdb shares with whoever instantiates them. Hidden in a program, the
  # library would bind to the program's exported copies half-initialised and crash in
  # openvdb::initialize(); at default visibility there is one copy, as in any program.
  set_source_files_properties(${CMAKE_SOURCE_DIR}/src/media/vdb_file.cpp PROPERTIES
                              COMPILE_OPTIONS "-fvisibility=default;-fno-visibility-inlines-hidden")
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                  OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT)
  find_package(nanobind CONFIG REQUIRED)
  nanobind_add_module(_musa NB_STATIC python/src/module.cpp)
  target_compile_options(_musa PRIVATE -Wall -Wextra)
  target_link_libraries(_musa PRIVATE musa_lib)
  install(TARGETS _musa LIBRARY DESTINATION musa)
endif()

add_executable(musa app/main.cpp)
target_compile_options(musa PRIVATE -Wall -Wextra)
target_link_libraries(musa PRIVATE musa_lib CLI11::CLI11)

if(MUSA_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(MUSA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
