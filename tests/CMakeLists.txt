# One Catch2 executable per folder under test, each test case registered with CTest by catch_discover_tests.
find_package(Catch2 2.13 REQUIRED)
include(Catch)

add_library(st_test_main STATIC test_main.cpp)
target_link_libraries(st_test_main PUBLIC Catch2::Catch2)

# Real public data beside the project (../shared/data); tests skip with a message when it is absent.
set(ST_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Folder of the shared public data")

function(st_add_test_suite name dir)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE st_test_main ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${ST_WARNINGS})
  target_compile_definitions(${name} PRIVATE ST_SHARED_DATA="${ST_SHARED_DATA}"
                             ST_BINARY_DIR="${CMAKE_BINARY_DIR}" ST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  catch_discover_tests(${name} TEST_PREFIX "${dir}: " PROPERTIES TIMEOUT 600)
endfunction()

st_add_test_suite(test_vision vision st_vision st_analytics)
st_add_test_suite(test_analytics analytics st_analytics)
st_add_test_suite(test_server server st_server)

# Browser tests of the web pages (tests/browser/run.mjs): Debian's headless chromium driven by
# playwright-core (`npm ci` in tests/browser, done by scripts/setup) against a real `smart-trocar serve`.
# The script exits 77 (skipped, with the reason) when chromium or node_modules are missing.
find_program(ST_NODE node)
if(ST_NODE)
  add_test(NAME "browser: web pages"
           COMMAND ${ST_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/run.mjs --binary $<TARGET_FILE:smart-trocar>
                   --screenshots ${CMAKE_BINARY_DIR}/browser-screenshots)
  set_tests_properties("browser: web pages" PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
