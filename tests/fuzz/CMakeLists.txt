# libFuzzer targets for the two loaders (HANDSIM_FUZZ=ON, clang only). They compile
# the loader sources themselves with -fsanitize=fuzzer,address,undefined, so only
# these two targets need building:
#   cmake -S . -B build-fuzz -DHANDSIM_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++-14 \
#         -DCMAKE_C_COMPILER=clang-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo
#   cmake --build build-fuzz --target fuzz_urdf fuzz_config -j2
#   bash scripts/run_fuzz.sh 60     # 60 s per target, corpus in tests/fuzz/corpus/
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "HANDSIM_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif()
set(HANDSIM_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

# the URDF loader and what it calls (model/ only)
add_executable(fuzz_urdf fuzz_urdf.cpp ${PROJECT_SOURCE_DIR}/model/urdf_loader.cpp ${PROJECT_SOURCE_DIR}/model/inertia_repair.cpp)
target_link_libraries(fuzz_urdf PRIVATE SimTKcommon Eigen3::Eigen ${urdfdom_LIBRARIES})

# parseConfig reaches every kind's own section, the object parser and the mesh
# loader: the whole library, instrumented (the same source lists as the layers)
add_executable(fuzz_config fuzz_config.cpp ${HANDSIM_MODEL_SOURCES} ${HANDSIM_SIM_SOURCES} ${HANDSIM_CONTROL_SOURCES} ${HANDSIM_PERCEPTION_SOURCES}
               ${HANDSIM_CONTACT_SOURCES} ${HANDSIM_EXPERIMENTS_SOURCES})
target_link_libraries(fuzz_config PRIVATE SimTKsimbody SimTKmath SimTKcommon Eigen3::Eigen handsim_cvode
                      ${urdfdom_LIBRARIES} yaml-cpp CLI11::CLI11 nlohmann_json::nlohmann_json
                      Qhull::qhullcpp Qhull::qhull_r)
target_compile_definitions(fuzz_config PRIVATE HANDSIM_VERSION="${PROJECT_VERSION}" HANDSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# only the file that writes it (source properties are per directory): a new revision recompiles one file
set_source_files_properties(${PROJECT_SOURCE_DIR}/experiments/runner.cpp PROPERTIES COMPILE_DEFINITIONS "HANDSIM_GIT_REV=\"${HANDSIM_GIT_REV}\"")

# relative paths in the seed configs (../../model/hands/...) resolve as in experiments/configs/
target_compile_definitions(fuzz_config PRIVATE HANDSIM_FUZZ_CONFIG_SOURCE="${PROJECT_SOURCE_DIR}/experiments/configs/fuzz.yaml")
foreach(t fuzz_urdf fuzz_config)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR} ${Simbody_INCLUDE_DIR} ${urdfdom_INCLUDE_DIRS})
  target_compile_options(${t} PRIVATE ${HANDSIM_FUZZ_FLAGS} -UNDEBUG)
  target_link_options(${t} PRIVATE ${HANDSIM_FUZZ_FLAGS})
endforeach()
