include(GoogleTest)

set(MUSA_TESTS test_math test_sampling test_shapes test_obj test_textures test_materials test_plastic test_lights test_directional test_detail test_media test_bad_inputs
               test_scene test_render test_film test_pixel_filter test_denoise test_cli test_layering test_job test_oidn test_ray_offsets test_merge test_preview test_ply test_batched test_mitsuba_xml test_gltf)
foreach(t ${MUSA_TESTS})
  add_executable(${t} ${t}.cpp)
  target_compile_options(${t} PRIVATE -Wall -Wextra)
  target_link_libraries(${t} PRIVATE musa_lib GTest::gtest GTest::gtest_main)
  target_compile_definitions(${t} PRIVATE
    MUSA_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    MUSA_BINARY="$<TARGET_FILE:musa>")
  gtest_discover_tests(${t} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  if(MUSA_PCH)  # one precompiled header for every suite (they share their flags)
    if(t STREQUAL "test_math")
      target_precompile_headers(${t} PRIVATE ${MUSA_PCH_HEADERS} <gtest/gtest.h>)
    else()
      target_precompile_headers(${t} REUSE_FROM test_math)
    endif()
  endif()
endforeach()
add_dependencies(test_cli musa)
add_dependencies(test_oidn musa)
# The preview's tests talk HTTP through Debian's cpp-httplib, built with these flags.
set_source_files_properties(test_preview.cpp PROPERTIES COMPILE_OPTIONS "${HTTPLIB_CFLAGS}" SKIP_PRECOMPILE_HEADERS ON)
