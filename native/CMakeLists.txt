cmake_minimum_required(VERSION 3.20)
project(agr_native LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
# Part sets are bit masks: without the popcnt instruction every popcount is a libgcc
# call (5 % of a RAGE search on the workshop model, measured with perf).
include(CheckCXXCompilerFlag)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  check_cxx_compiler_flag(-mpopcnt AGR_HAS_POPCNT)
  if(AGR_HAS_POPCNT)
    add_compile_options(-mpopcnt)
  endif()
endif()
include(CheckIPOSupported)
check_ipo_supported(RESULT agr_ipo OUTPUT agr_ipo_message LANGUAGES CXX)
if(agr_ipo)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ON)
endif()

option(AGR_BINDINGS "build the Python extension agr._native" ON)
option(AGR_NATIVE_TOOLS "build the native benchmark driver and the C++ tests" OFF)
option(AGR_SANITIZE "build with AddressSanitizer and UBSan (native tools only)" OFF)
if(AGR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
endif()

add_library(agr_core STATIC
  src/agr_model.cpp
  src/exact_belief.cpp
  src/guided_rollout.cpp
  src/rocksample.cpp
)
target_include_directories(agr_core PUBLIC include)
find_package(Threads REQUIRED)
target_link_libraries(agr_core PUBLIC Threads::Threads)
target_compile_options(agr_core PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Werror=return-type)

if(AGR_BINDINGS)
  find_package(Python 3.11 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(_native MODULE bindings/module.cpp)
  target_link_libraries(_native PRIVATE agr_core)
  target_compile_options(_native PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion)
  install(TARGETS _native LIBRARY DESTINATION agr)
  install(FILES bindings/_native.pyi DESTINATION agr)
endif()

# Native tools, outside the Python package:
#   cmake -S native -B build/native -DAGR_BINDINGS=OFF -DAGR_NATIVE_TOOLS=ON \
#         -DCMAKE_BUILD_TYPE=RelWithDebInfo   (add -DAGR_SANITIZE=ON for ASan + UBSan)
if(AGR_NATIVE_TOOLS)
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g -DNDEBUG")
  add_executable(agr_bench tools/bench_search.cpp)
  target_link_libraries(agr_bench PRIVATE agr_core)
  target_compile_options(agr_bench PRIVATE -Wall -Wextra -Wshadow)
  add_executable(agr_native_tests tools/test_core.cpp)
  target_link_libraries(agr_native_tests PRIVATE agr_core)
  target_compile_options(agr_native_tests PRIVATE -Wall -Wextra -Wshadow)
endif()
