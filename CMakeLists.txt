cmake_minimum_required(VERSION 3.20)
# FindHDF5 needs the C language enabled.
project(quadmc VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(QUADMC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(QUADMC_BUILD_BENCHMARKS "Build the Google Benchmark programs (not run by ctest)" ON)
set(QUADMC_MPI "AUTO" CACHE STRING "MPI execution of quadmc run: AUTO (if found), ON or OFF")
set_property(CACHE QUADMC_MPI PROPERTY STRINGS AUTO ON OFF)

option(QUADMC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (scripts/sanitize.sh)" OFF)
option(QUADMC_FUZZ "Build the libFuzzer harnesses of tests/fuzz with clang (scripts/fuzz.sh)" OFF)

# Determinism and NaN detection need IEEE semantics: never -ffast-math, and no fused
# multiply-add (the scalar and the batched engine, built for different instruction sets,
# must round every operation alike: docs/design.md, "Batched engine").
add_compile_options(-Wall -Wextra -fno-fast-math -ffp-contract=off)
# The instruction-set paths (docs/design.md, "Batched engine") are Highway's targets AVX3
# (AVX-512), AVX2 and the static target (the x86-64 baseline), each unit of vector code
# compiled once per target through hwy/foreach_target.h. Sanitizer and fuzzing builds
# (whose loops are not flattened: a batch would then cross functions built for different
# instruction sets) build the static target only.
if(QUADMC_SANITIZE OR QUADMC_FUZZ)
  # One instruction-set path: these builds are not flattened, and a batch passed between
  # functions built for different targets would meet two vector ABIs. The sanitizer
  # build's one path is AVX2 with FMA (it runs on an AVX2 CPU), whose math gives the
  # golden digests' bits (docs/design.md, "Identity across paths"); the fuzzing build's
  # is the baseline (its harnesses compute no trajectories).
  add_compile_definitions(HWY_COMPILE_ONLY_STATIC)
  if(QUADMC_SANITIZE)
    add_compile_options(-mavx2 -mfma -mbmi -mbmi2 -mf16c -maes -mpclmul)
  endif()
else()
  add_compile_definitions("HWY_DISABLED_TARGETS=(HWY_SSSE3|HWY_SSE4|HWY_AVX3_DL)")
endif()
if(QUADMC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(QUADMC_FUZZ)
  # Coverage for the library; the harnesses link the fuzzer's main (tests/fuzz).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(Boost 1.71 REQUIRED COMPONENTS program_options)
find_package(OpenMP REQUIRED COMPONENTS CXX)
# Highway (Debian libhwy-dev): the vector math of the batched engine and, one lane of it,
# the scalar engine's (math/simd.hpp; chosen by measurement, docs/design.md). Its headers
# only: quadmc checks the CPU itself (src/simd/simd.cpp); libhwy is linked by the tests
# that compare that check with Highway's and by the vector-math benchmark.
find_path(HWY_INCLUDE_DIR hwy/highway.h REQUIRED)
find_library(HWY_LIBRARY hwy REQUIRED)

# Provenance: version and git commit baked into the binary.
execute_process(
  COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  OUTPUT_VARIABLE QUADMC_GIT_COMMIT
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT QUADMC_GIT_COMMIT)
  set(QUADMC_GIT_COMMIT "unknown")
endif()
configure_file(cmake/build_info.hpp.in
               ${CMAKE_BINARY_DIR}/generated/quadmc/build_info.hpp @ONLY)

file(GLOB_RECURSE QUADMC_CORE_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_SOURCE_DIR}/src/math/*.cpp
     ${CMAKE_SOURCE_DIR}/src/simd/*.cpp
     ${CMAKE_SOURCE_DIR}/src/model/*.cpp
     ${CMAKE_SOURCE_DIR}/src/control/*.cpp
     ${CMAKE_SOURCE_DIR}/src/sim/*.cpp
     ${CMAKE_SOURCE_DIR}/src/study/*.cpp
     ${CMAKE_SOURCE_DIR}/src/io/*.cpp
     ${CMAKE_SOURCE_DIR}/src/workflow/*.cpp)

# The variant registry's units: one per variant, generated from src/sim/registry.def.
include(cmake/registry.cmake)
quadmc_registry_sources(${CMAKE_SOURCE_DIR}/src/sim/registry.def QUADMC_VARIANT_SOURCES)

add_library(quadmc_core STATIC ${QUADMC_CORE_SOURCES} ${QUADMC_VARIANT_SOURCES})
target_include_directories(quadmc_core PUBLIC
  ${CMAKE_SOURCE_DIR}/include
  ${CMAKE_BINARY_DIR}/generated)
# Internal headers of the library (src/: HDF5 wrapper, closed-loop skeleton, plants,
# controllers) are included as "io/h5.hpp", "sim/closed_loop.hpp", ...
target_include_directories(quadmc_core PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_include_directories(quadmc_core SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_compile_definitions(quadmc_core PUBLIC ${HDF5_DEFINITIONS})
target_link_libraries(quadmc_core PUBLIC
  Eigen3::Eigen ${HDF5_CXX_LIBRARIES} ${HDF5_LIBRARIES} Boost::boost Boost::program_options
  OpenMP::OpenMP_CXX ${CMAKE_DL_LIBS})
target_include_directories(quadmc_core SYSTEM PUBLIC ${HWY_INCLUDE_DIR})
# Flags of the AVX2 path, for the benchmark that measures AVX2 vector-math libraries.
set(QUADMC_SIMD_FLAGS_AVX2 -mavx2 -mfma -mbmi -mbmi2 -mf16c -maes -mpclmul)
# Eigen's own packet code would order double expressions differently from batch ones,
# and differently per instruction set: the kernels' Eigen expressions are plain scalar
# code, vectorised across samples by the batch type instead.
target_compile_definitions(quadmc_core PUBLIC EIGEN_DONT_VECTORIZE)

file(GLOB QUADMC_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.cpp)
add_executable(quadmc ${QUADMC_CLI_SOURCES})
target_link_libraries(quadmc PRIVATE quadmc_core Boost::program_options)
target_include_directories(quadmc PRIVATE ${CMAKE_SOURCE_DIR}/src)
if(QUADMC_MPI STREQUAL "ON")
  find_package(MPI REQUIRED COMPONENTS CXX)
elseif(QUADMC_MPI STREQUAL "AUTO")
  find_package(MPI QUIET COMPONENTS CXX)
endif()
if(MPI_CXX_FOUND AND NOT QUADMC_MPI STREQUAL "OFF")
  target_compile_definitions(quadmc PRIVATE QUADMC_HAVE_MPI=1)
  target_link_libraries(quadmc PRIVATE MPI::MPI_CXX)
  set(QUADMC_HAVE_MPI ON)
  message(STATUS "quadmc: MPI found: mpirun -np K quadmc run ... distributes studies")
else()
  set(QUADMC_HAVE_MPI OFF)
  message(STATUS "quadmc: building without MPI")
endif()

install(TARGETS quadmc RUNTIME DESTINATION bin)
# The plug-in ABI and the CMake package that builds plug-ins out of tree
# (find_package(quadmc CONFIG) + quadmc_add_controller; docs/plugins.md).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/include/quadmc
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h" PATTERN "*.hpp")
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/quadmcConfig.cmake.in
  ${CMAKE_BINARY_DIR}/generated/quadmcConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/quadmc
  PATH_VARS CMAKE_INSTALL_INCLUDEDIR CMAKE_INSTALL_BINDIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/generated/quadmcConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/generated/quadmcConfig.cmake
              ${CMAKE_BINARY_DIR}/generated/quadmcConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/quadmc)

# Python module (docs/design.md, "Python module"): built when pybind11 is found, against
# Debian's /usr/bin/python3 unless Python_EXECUTABLE says otherwise; importable from
# ${CMAKE_BINARY_DIR}/python (PYTHONPATH) and installed with cmake --install.
set(QUADMC_PYTHON "AUTO" CACHE STRING "Python module: AUTO (if pybind11 is found), ON or OFF")
set_property(CACHE QUADMC_PYTHON PROPERTY STRINGS AUTO ON OFF)
set(QUADMC_HAVE_PYTHON OFF)
if(NOT QUADMC_PYTHON STREQUAL "OFF" AND NOT QUADMC_SANITIZE AND NOT QUADMC_FUZZ)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  if(QUADMC_PYTHON STREQUAL "ON")
    find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
    find_package(pybind11 CONFIG REQUIRED)
  else()
    find_package(Python 3 QUIET COMPONENTS Interpreter Development.Module)
    if(Python_FOUND)
      find_package(pybind11 CONFIG QUIET)
    endif()
  endif()
  if(pybind11_FOUND)
    set(QUADMC_HAVE_PYTHON ON)
    # The module links the core into its shared object: the core is compiled
    # position-independent (-fno-semantic-interposition keeps the inlining -fPIC would
    # forbid). Measured on 8 paired whole-process runs of bench64 on one thread: PIC / PIE
    # CLI = 1.001 (median wall and CPU), so the CLI uses the same library.
    set_target_properties(quadmc_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(quadmc_core PRIVATE -fno-semantic-interposition)
    set(QUADMC_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
    pybind11_add_module(_quadmc ${CMAKE_SOURCE_DIR}/src/python/module.cpp
                        ${CMAKE_SOURCE_DIR}/src/python/controllers.cpp)
    target_link_libraries(_quadmc PRIVATE quadmc_core)
    target_include_directories(_quadmc PRIVATE ${CMAKE_SOURCE_DIR}/src)
    set_target_properties(_quadmc PROPERTIES LIBRARY_OUTPUT_DIRECTORY
                                             ${QUADMC_PYTHON_DIR}/quadmc)
    file(GLOB QUADMC_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/python/quadmc/*.py)
    foreach(f ${QUADMC_PY_SOURCES})
      get_filename_component(n ${f} NAME)
      configure_file(${f} ${QUADMC_PYTHON_DIR}/quadmc/${n} COPYONLY)
    endforeach()
    set(QUADMC_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
        "Where cmake --install puts the quadmc Python package (relative to the prefix)")
    install(TARGETS _quadmc LIBRARY DESTINATION ${QUADMC_PYTHON_INSTALL_DIR}/quadmc)
    install(FILES ${QUADMC_PY_SOURCES} DESTINATION ${QUADMC_PYTHON_INSTALL_DIR}/quadmc)
    message(STATUS "quadmc: Python module for ${Python_EXECUTABLE} in ${QUADMC_PYTHON_DIR}")
  else()
    message(STATUS "quadmc: building without the Python module (pybind11 not found)")
  endif()
endif()

if(QUADMC_FUZZ)
  add_subdirectory(tests/fuzz)
elseif(QUADMC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
