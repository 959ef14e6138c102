# Google Benchmark programs: bench/<name>_bench.cc, one executable each. Results go into
# docs/performance.md (machine, numbers, date); never timing assertions in unit tests.
file(GLOB _benches CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc")
foreach(_b ${_benches})
  get_filename_component(_name ${_b} NAME_WE)
  add_executable(${_name} ${_b})
  target_link_libraries(${_name} PRIVATE pbd_sessions pbd_vision pbd_io pbd_core benchmark::benchmark_main)
  target_compile_definitions(${_name} PRIVATE
    PBD_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PBD_SHARED_DATA_DIR="${PBD_SHARED_DATA_DIR}")
endforeach()
