# libFuzzer targets (clang only: the `asan` preset builds them).
foreach(t fuzz_scene fuzz_obj fuzz_ply fuzz_image fuzz_part fuzz_xml)
  if(t STREQUAL "fuzz_xml")  # the scene target, reading Mitsuba 3 XML
    add_executable(${t} fuzz_scene.cpp)
    target_compile_definitions(${t} PRIVATE MUSA_FUZZ_SCENE="${CMAKE_SOURCE_DIR}/scenes/mitsuba/fuzz-input.xml")
  else()
    add_executable(${t} ${t}.cpp)
  endif()
  target_compile_options(${t} PRIVATE -Wall -Wextra)
  target_link_libraries(${t} PRIVATE musa_lib)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${t} PRIVATE MUSA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()
