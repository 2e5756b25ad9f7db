find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per *_test.cpp (a test of the same name as its concept).
file(GLOB HANDSIM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${HANDSIM_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE handsim GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    HANDSIM_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    HANDSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HANDSIM_CLI="$<TARGET_FILE:handsim_cli>")
  handsim_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()

add_test(NAME layering COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering_check.sh ${PROJECT_SOURCE_DIR})
add_test(NAME layering_self_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering_check.sh --self-test ${PROJECT_SOURCE_DIR})
# Every citation resolves in docs/references.md (tests/citations_check.sh).
add_test(NAME citations COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/citations_check.sh ${PROJECT_SOURCE_DIR})
add_test(NAME plots COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plots_test.sh ${PROJECT_SOURCE_DIR})
# SIGKILL a real sweep at seeded random moments and resume (tests/crash_safety_test.sh).
add_test(NAME crash_safety COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/crash_safety_test.sh $<TARGET_FILE:handsim_cli> 9)
set_tests_properties(crash_safety PROPERTIES TIMEOUT 300)
# SIGINT a real run and SIGTERM a real sweep, then resume (tests/signal_resume_test.sh).
add_test(NAME signal_resume COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/signal_resume_test.sh $<TARGET_FILE:handsim_cli>)
set_tests_properties(signal_resume PROPERTIES TIMEOUT 120)
# handsim view's page in headless Chromium (tests/view_browser_test.sh; 77: no chromium).
add_test(NAME view_browser COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/view_browser_test.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:handsim_cli>)
set_tests_properties(view_browser PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
# The Python module (python/, built when pybind11 is found): pytest on tests/python with the
# build's package on PYTHONPATH and the same build's CLI for the byte-for-byte comparisons
# (77, skipped: the module was not built).
if(HANDSIM_BUILD_PYTHON)
  if(DEFINED Python_EXECUTABLE)
    set(HANDSIM_TEST_PYTHON ${Python_EXECUTABLE})
  else()
    set(HANDSIM_TEST_PYTHON /usr/bin/python3)
  endif()
  add_test(NAME python COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python
           HANDSIM_CLI=$<TARGET_FILE:handsim_cli> HANDSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}
           ${HANDSIM_TEST_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
endif()
