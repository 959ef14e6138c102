find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per layer, built from tests/<layer>/*_test.cc (mirrors the source tree).
function(pbd_layer_tests layer)
  file(GLOB _src CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_test.cc")
  if(NOT _src)
    return()
  endif()
  set(_exe pbd_${layer}_tests)
  add_executable(${_exe} ${_src} ${CMAKE_CURRENT_SOURCE_DIR}/test_support.cc)
  target_link_libraries(${_exe} PRIVATE ${ARGN} GTest::gtest GTest::gmock GTest::gtest_main)
  target_include_directories(${_exe} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${_exe} PRIVATE
    PBD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PBD_SHARED_DATA_DIR="${PBD_SHARED_DATA_DIR}"
    PBD_BINARY_DIR="${PROJECT_BINARY_DIR}"
    PBD_EXE="$<TARGET_FILE:pbd>")
  set(_extra)
  if(PBD_SANITIZE AND layer STREQUAL "render")
    # clang 14's LeakSanitizer tracer crashes at the exit of the render suite's GL processes
    # (google/sanitizers#1353; deterministic for PanelsGoldenTest.ReviewScreen since the core
    # library links NLopt and Qhull): ASan and UBSan stay on, leak checks stay with the other suites,
    # which render too (docs/building.md).
    set(_extra ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=set:detect_leaks=0:abort_on_error=1")
  endif()
  gtest_discover_tests(${_exe} DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS ${layer} ENVIRONMENT "PBD_TEST_TMP=${PROJECT_BINARY_DIR}/test_tmp" ${_extra})
endfunction()

pbd_layer_tests(core pbd_core)
pbd_layer_tests(io pbd_io pbd_core nlohmann_json::nlohmann_json)
pbd_layer_tests(render pbd_render pbd_core)
pbd_layer_tests(vision pbd_vision pbd_core)
pbd_layer_tests(sessions pbd_sessions nlohmann_json::nlohmann_json)
pbd_layer_tests(app pbd_sessions)
if(TARGET pbd_app_tests)
  add_dependencies(pbd_app_tests pbd)
endif()

# Layering: an upward #include (design.md) fails this test.
add_test(NAME layering COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_layers.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(layering PROPERTIES LABELS lint)

# libFuzzer targets: one per parser, tests/fuzz/<name>_fuzz.cc, each run for a bounded time.
if(PBD_FUZZ)
  set(PBD_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz target runs in the tests")
  file(GLOB _fuzz CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/*_fuzz.cc")
  foreach(_f ${_fuzz})
    get_filename_component(_name ${_f} NAME_WE)
    add_executable(${_name} ${_f})
    target_link_libraries(${_name} PRIVATE pbd_io pbd_core)
    target_compile_options(${_name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${_name} PRIVATE -fsanitize=fuzzer)
    set(_corpus ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${_name})
    set(_work ${PROJECT_BINARY_DIR}/fuzz_work/${_name})
    add_test(NAME fuzz.${_name}
      COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/run_fuzzer.sh $<TARGET_FILE:${_name}> ${_corpus} ${_work} ${PBD_FUZZ_SECONDS})
    set_tests_properties(fuzz.${_name} PROPERTIES LABELS fuzz TIMEOUT 600)
  endforeach()
endif()

# The review report in headless Chromium and ajv validation of every emitted file
# (tests/browser/report.test.mjs). Needs node, Debian's chromium and tests/browser/node_modules
# (scripts/setup.sh --test installs them). Under the sanitizers it takes about 2.4 min on the
# 2-core CI machine (it renders a report with a robot's execution video): the timeout leaves room.
find_program(PBD_NODE node)
if(PBD_NODE)
  add_test(NAME browser.report
    COMMAND ${PBD_NODE} ${PROJECT_SOURCE_DIR}/tests/browser/report.test.mjs $<TARGET_FILE:pbd>
            ${PROJECT_BINARY_DIR}/test_tmp/browser_report ${PROJECT_SOURCE_DIR})
  # COST: ctest starts it first (a fresh build tree has no timings), not last beside an idle core.
  set_tests_properties(browser.report PROPERTIES LABELS browser TIMEOUT 600 COST 1000)
endif()
