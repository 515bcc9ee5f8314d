cmake_minimum_required(VERSION 3.20)
project(agr_native LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
include(CheckIPOSupported)
check_ipo_supported(RESULT agr_ipo OUTPUT agr_ipo_message LANGUAGES CXX)
if(agr_ipo)
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ON)
endif()

find_package(Python 3.11 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

add_library(agr_core STATIC
  src/agr_model.cpp
  src/exact_belief.cpp
  src/guided_rollout.cpp
  src/rocksample.cpp
)
target_include_directories(agr_core PUBLIC include)
target_compile_options(agr_core PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Werror=return-type)

pybind11_add_module(_native MODULE bindings/module.cpp)
target_link_libraries(_native PRIVATE agr_core)
target_compile_options(_native PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion)
install(TARGETS _native LIBRARY DESTINATION agr)
install(FILES bindings/_native.pyi DESTINATION agr)
