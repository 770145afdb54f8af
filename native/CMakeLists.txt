# symcorr native code: one static core library, the CLI, the Python module,
# the GoogleTest suite and the benchmarks. Sources are globbed per stage folder
# (native/src/<stage>/*.cpp), so adding a file to a stage needs no CMake edit.

file(GLOB_RECURSE SYMCORR_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(symcorr_core STATIC ${SYMCORR_CORE_SOURCES})
target_include_directories(symcorr_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(symcorr_core
  PUBLIC Eigen3::Eigen
  PRIVATE OpenMeshCore OpenMeshTools CGAL::CGAL OpenVDB::openvdb nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(symcorr_core PRIVATE _USE_MATH_DEFINES CGAL_EIGEN3_ENABLED
                           SYMCORR_VERSION_STRING="${PROJECT_VERSION}")
target_compile_options(symcorr_core PRIVATE -Wall -Wextra -Wno-unused-parameter -Wno-deprecated-declarations)

# Command-line tool: build/bin/symcorr
file(GLOB SYMCORR_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(symcorr_cli ${SYMCORR_CLI_SOURCES})
set_target_properties(symcorr_cli PROPERTIES OUTPUT_NAME symcorr)
target_link_libraries(symcorr_cli PRIVATE symcorr_core)

# Benchmarks: build/bin/symcorr_bench
file(GLOB SYMCORR_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
if(SYMCORR_BENCH_SOURCES)
  add_executable(symcorr_bench ${SYMCORR_BENCH_SOURCES})
  target_link_libraries(symcorr_bench PRIVATE symcorr_core)
endif()

if(SYMCORR_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(SYMCORR_BUILD_TESTS)
  find_package(GTest REQUIRED)
  file(GLOB_RECURSE SYMCORR_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*_test.cpp)
  add_executable(symcorr_tests ${SYMCORR_TEST_SOURCES})
  target_include_directories(symcorr_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests ${CMAKE_CURRENT_SOURCE_DIR}/src)  # src: private headers under test
  target_link_libraries(symcorr_tests PRIVATE symcorr_core GTest::gtest GTest::gtest_main)
  # Real-data tests read ../shared/data (relative to the repo root) unless SYMCORR_DATA is set.
  target_compile_definitions(symcorr_tests PRIVATE
    SYMCORR_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  include(GoogleTest)
  gtest_discover_tests(symcorr_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endif()
