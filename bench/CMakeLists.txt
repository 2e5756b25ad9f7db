# Google Benchmark programs: one per *_bench.cpp. Timings live here, never in tests.
file(GLOB HANDSIM_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${HANDSIM_BENCHES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE handsim benchmark::benchmark benchmark::benchmark_main)
  handsim_warnings(${name})
endforeach()
