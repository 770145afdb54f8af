# Fuzz targets and the sanitizer build of the file parsers (issue 18). A separate, small project
# built with clang: the parsers and their unit tests compile in about a minute, where a sanitizer
# build of the whole engine (CGAL, OpenVDB) would take most of CI's time. Run by scripts/fuzz.sh.
cmake_minimum_required(VERSION 3.16)
project(symcorr_fuzz CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(GTest REQUIRED)

set(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/..)
set(PARSER_SOURCES
    ${ROOT}/src/io/read_mesh.cpp ${ROOT}/src/io/read_off.cpp ${ROOT}/src/io/read_obj.cpp
    ${ROOT}/src/io/read_ply.cpp ${ROOT}/src/io/read_stl.cpp ${ROOT}/src/io/atomic_file.cpp
    ${ROOT}/src/io/skeleton_json.cpp ${ROOT}/src/core/validate_mesh.cpp ${ROOT}/src/core/mesh.cpp
    ${ROOT}/src/core/topology.cpp ${ROOT}/src/skeleton/skeleton.cpp)
set(SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g -O1)

# The parsers instrumented for libFuzzer and the sanitizers.
add_library(parsers_fuzz STATIC ${PARSER_SOURCES})
target_include_directories(parsers_fuzz PUBLIC ${ROOT}/include)
target_link_libraries(parsers_fuzz PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_options(parsers_fuzz PUBLIC ${SANITIZE} -fsanitize=fuzzer-no-link)
target_link_options(parsers_fuzz PUBLIC -fsanitize=address,undefined)

foreach(format off obj ply stl)
  add_executable(fuzz_${format} fuzz_mesh.cpp)
  target_compile_definitions(fuzz_${format} PRIVATE SYMCORR_FUZZ_FORMAT="${format}")
  target_link_libraries(fuzz_${format} PRIVATE parsers_fuzz)
  target_link_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
endforeach()
add_executable(fuzz_skeleton_json fuzz_skeleton_json.cpp)
target_link_libraries(fuzz_skeleton_json PRIVATE parsers_fuzz)
target_link_options(fuzz_skeleton_json PRIVATE -fsanitize=fuzzer)

# The parsers' unit tests under AddressSanitizer + UndefinedBehaviorSanitizer.
add_library(parsers_asan STATIC ${PARSER_SOURCES} ${ROOT}/src/shapes/primitives.cpp)
target_include_directories(parsers_asan PUBLIC ${ROOT}/include ${ROOT}/tests)
target_link_libraries(parsers_asan PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_options(parsers_asan PUBLIC ${SANITIZE})
target_link_options(parsers_asan PUBLIC -fsanitize=address,undefined)
add_executable(parser_tests_asan ${ROOT}/tests/io/mesh_parsers_test.cpp ${ROOT}/tests/io/read_mesh_test.cpp
)
target_link_libraries(parser_tests_asan PRIVATE parsers_asan GTest::gtest GTest::gtest_main)
