# Benchmarks read the source tree's configs and hands.
add_compile_definitions(HANDSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Google Benchmark programs: one per *_bench.cpp. Timings live here, never in tests.
file(GLOB HANDSIM_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${HANDSIM_BENCHES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE handsim benchmark::benchmark benchmark::benchmark_main)
  handsim_warnings(${name})
endforeach()

# Work-precision of handsim's integrators on the planar finger into a wall (bench/run.sh).
add_executable(handsim_work_precision ${CMAKE_CURRENT_SOURCE_DIR}/work_precision.cpp)
target_link_libraries(handsim_work_precision PRIVATE handsim)
handsim_warnings(handsim_work_precision)

# The MuJoCo peer of the same scenario: built only for the benchmark, when MuJoCo is found.
find_package(mujoco QUIET)
option(HANDSIM_BENCH_MUJOCO "Build the MuJoCo peer benchmark (needs libmujoco-dev)" ${mujoco_FOUND})
if(HANDSIM_BENCH_MUJOCO)
  if(NOT mujoco_FOUND)
    message(FATAL_ERROR "HANDSIM_BENCH_MUJOCO is ON but MuJoCo was not found (apt-get install libmujoco-dev)")
  endif()
  add_executable(handsim_mujoco_peer ${CMAKE_CURRENT_SOURCE_DIR}/mujoco_peer.cpp)
  target_link_libraries(handsim_mujoco_peer PRIVATE handsim mujoco::mujoco)
  handsim_warnings(handsim_mujoco_peer)
  # MuJoCo peer of the kind-grasp mug example, timed side by side with handsim.
  add_executable(handsim_mujoco_grasp_peer ${CMAKE_CURRENT_SOURCE_DIR}/mujoco_grasp_peer.cpp)
  target_link_libraries(handsim_mujoco_grasp_peer PRIVATE handsim mujoco::mujoco)
  handsim_warnings(handsim_mujoco_grasp_peer)
endif()
