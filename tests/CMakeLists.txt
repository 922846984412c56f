find_package(GTest REQUIRED)
include(GoogleTest)

# The paths the tests need (support/test_paths.hpp), in one generated unit: the test
# units' own compile commands carry no path of this clone or build, so ccache serves them
# to a fresh clone of the same commit.
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/test_paths.cpp CONTENT
"#include \"support/test_paths.hpp\"
namespace quadmc::test {
const char* exe_path() { return \"$<TARGET_FILE:quadmc>\"; }
const char* source_dir() { return \"${CMAKE_SOURCE_DIR}\"; }
const char* plugin_dir() { return \"${CMAKE_BINARY_DIR}/plugins\"; }
}  // namespace quadmc::test
")
add_library(quadmc_test_paths STATIC ${CMAKE_CURRENT_BINARY_DIR}/test_paths.cpp)
target_include_directories(quadmc_test_paths PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# One GoogleTest binary per layer: tests/<layer>/*_test.cpp.
set(QUADMC_TEST_LAYERS math model control sim study io cli perf golden)
foreach(layer ${QUADMC_TEST_LAYERS})
  file(GLOB layer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_test.cpp)
  if(NOT layer_sources)
    continue()
  endif()
  add_executable(${layer}_tests ${layer_sources})
  target_link_libraries(${layer}_tests PRIVATE quadmc_core quadmc_test_paths GTest::gtest
                        GTest::gtest_main)
  # Internal headers (src/: the closed-loop skeleton, plants, controllers) are
  # reachable from tests as "sim/...".
  target_include_directories(${layer}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                             ${CMAKE_SOURCE_DIR}/src)
  if(layer STREQUAL "cli" OR layer STREQUAL "golden")
    add_dependencies(${layer}_tests quadmc)
    if(QUADMC_HAVE_MPI AND MPIEXEC_EXECUTABLE)
      target_compile_definitions(${layer}_tests PRIVATE QUADMC_MPIEXEC="${MPIEXEC_EXECUTABLE}")
    endif()
  endif()
  gtest_discover_tests(${layer}_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${layer})
endforeach()
# The engine tests once per instruction-set path (QUADMC_SIMD), whatever the CPU's best:
# a path this machine or build lacks is reported by ctest as Skipped (the test's own
# message names it), never passed silently.
# Not in the sanitizer build: it compiles one path (AVX2) for everything, so these would
# run the discovered BatchedEngine.* tests twice more on the same code (2 min under ASan).
if(NOT QUADMC_SANITIZE)
  foreach(path baseline avx2 avx512)
    add_test(NAME engine_identity_${path}
             COMMAND sim_tests
                     --gtest_filter=BatchedEngine.*:TestLawVariant.*)
    set_tests_properties(engine_identity_${path} PROPERTIES
      ENVIRONMENT QUADMC_SIMD=${path} LABELS sim TIMEOUT 300
      SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\] [1-9]")
  endforeach()
endif()
# The ground-truth check of the Sobol intervals (issue 36): 20 sensitivity studies of a
# hover case with analytic indices, about 60 s of CPU; its discovered copy skips itself.
add_test(NAME sensitivity_ground_truth
         COMMAND cli_tests
                 --gtest_filter=SensitivityCli.ReplicateIntervalsCoverTheGroundTruthAtTheSeedToSeedSpread)
set_tests_properties(sensitivity_ground_truth PROPERTIES
  ENVIRONMENT QUADMC_GROUND_TRUTH=1 LABELS "cli;slow" TIMEOUT 600
  SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\] [1-9]")
# Highway's own CPU check, against which tests/math/simd_test.cpp compares quadmc's.
target_link_libraries(math_tests PRIVATE ${HWY_LIBRARY})

# The plotting scripts on real quadmc output (skipped when the Python modules are absent).
add_test(NAME plot_scripts_smoke
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/plot_smoke.sh $<TARGET_FILE:quadmc>
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(plot_scripts_smoke PROPERTIES SKIP_RETURN_CODE 77 LABELS scripts
                     TIMEOUT 300)

# quadmc_plot's failure table counted from statuses follows quadmc's rule (invalid cases
# are not in the rate's denominator).
add_test(NAME plot_failure_table
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/plot_failure_table_test.py)
set_tests_properties(plot_failure_table PROPERTIES SKIP_RETURN_CODE 77 LABELS scripts
                     TIMEOUT 60)

# report.py's settings section: what differs from `quadmc list`'s defaults, any section.
add_test(NAME report_settings
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/report_settings_test.py
                 $<TARGET_FILE:quadmc>)
set_tests_properties(report_settings PROPERTIES SKIP_RETURN_CODE 77 LABELS scripts
                     TIMEOUT 60)

# report.py and plot_study.py write by quadmc's output rule: no link, FIFO, hard link or
# input replaced; a failed write keeps the old file and leaves no temporary (issue 38).
add_test(NAME script_outputs
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/script_outputs_test.py
                 $<TARGET_FILE:quadmc>)
set_tests_properties(script_outputs PROPERTIES SKIP_RETURN_CODE 77 LABELS scripts
                     TIMEOUT 120)

# report.py and figures_index.py pages in headless Chromium: no console errors, non-blank
# screenshots (skipped when chromium or the Python modules are absent).
add_test(NAME report_browser
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/report_browser_test.py
                 $<TARGET_FILE:quadmc> ${CMAKE_SOURCE_DIR})
set_tests_properties(report_browser PROPERTIES SKIP_RETURN_CODE 77 LABELS scripts
                     TIMEOUT 180)

# AVX code only inside Highway's per-target namespaces (the paths of src/simd/ and of the
# variant units): no shared inline function compiled for AVX2 or AVX-512 reaches baseline
# code (docs/design.md, "Batched engine").
# (Not in the sanitizer build, which is built for its one path, AVX2, throughout.)
if(NOT QUADMC_SANITIZE)
  add_test(NAME isa_isolation
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/isa_isolation_test.py
                   $<TARGET_FILE:quadmc>)
  set_tests_properties(isa_isolation PROPERTIES SKIP_RETURN_CODE 77 LABELS perf TIMEOUT 120)
endif()

# Every figure config's header lists each key it sets (stated / chosen with value / quadmc
# settings) once, and its "defaults relied on" are real keys with quadmc's defaults.
add_test(NAME figure_ini_headers
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/figure_ini_headers_test.py
                 --quadmc $<TARGET_FILE:quadmc> ${CMAKE_SOURCE_DIR}/experiments/figures)
set_tests_properties(figure_ini_headers PROPERTIES LABELS scripts TIMEOUT 60)

# The generated reference pages (docs/reference/*.md: commands, config keys, exit codes,
# HDF5 layout) are what scripts/gen_reference.py writes from this binary today (skipped
# when numpy/h5py are absent).
add_test(NAME docs_reference_fresh
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/gen_reference.py --check
                 --quadmc $<TARGET_FILE:quadmc>)
set_tests_properties(docs_reference_fresh PROPERTIES SKIP_RETURN_CODE 77 LABELS scripts
                     TIMEOUT 120)

# The CI template .github/workflows/robustness.yml, its steps run in order in a clean clone
# of HEAD (a build of the quadmc target: through ccache when installed, so it costs what
# the suite's own build left to compile).
add_test(NAME ci_workflow
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/workflow_test.py
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(ci_workflow PROPERTIES SKIP_RETURN_CODE 77 LABELS scripts
                     TIMEOUT 1800 RUN_SERIAL TRUE)

# Subset simulation against OpenTURNS' SubsetSampling on the same benchmarks and budget
# (tests/study/subset_simulation_test.cpp): the reported CoV within 30 % (issue 39).
add_test(NAME subset_openturns
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/subset_openturns_test.py
                 $<TARGET_FILE:study_tests>)
set_tests_properties(subset_openturns PROPERTIES SKIP_RETURN_CODE 77 LABELS scripts
                     TIMEOUT 300)

# The documentation site (mkdocs.yml, docs/) builds with `mkdocs build --strict`: every
# page in the nav exists, no link points at a missing page or image. MkDocs is in the
# test packages of scripts/setup_env.sh; without it the test fails (not skipped), so a
# machine that lost it is noticed.
find_program(QUADMC_MKDOCS mkdocs)
add_test(NAME docs_site
         COMMAND ${QUADMC_MKDOCS} build --strict --quiet -f ${CMAKE_SOURCE_DIR}/mkdocs.yml
                 -d ${CMAKE_CURRENT_BINARY_DIR}/site)
set_tests_properties(docs_site PROPERTIES LABELS scripts TIMEOUT 120)

# Benchmarks: built, not run by ctest (scripts/bench.sh runs them).
if(QUADMC_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(quadmc_bench ${CMAKE_CURRENT_SOURCE_DIR}/bench/quadmc_bench.cpp)
    target_link_libraries(quadmc_bench PRIVATE quadmc_core benchmark::benchmark)
    target_include_directories(quadmc_bench PRIVATE ${CMAKE_SOURCE_DIR}/src)
    # The vector-math library comparison behind the choice of Highway (docs/design.md,
    # "Batched engine"): SLEEF, xsimd, Highway and glibc, speed and lane identity. Built
    # for AVX2 (it measures the AVX2 variants); run by hand.
    find_library(SLEEF_LIBRARY sleef)
    find_path(XSIMD_INCLUDE_DIR xsimd/xsimd.hpp)
    if(SLEEF_LIBRARY AND XSIMD_INCLUDE_DIR)
      add_executable(vector_math_bench ${CMAKE_CURRENT_SOURCE_DIR}/bench/vector_math_bench.cpp)
      target_compile_options(vector_math_bench PRIVATE ${QUADMC_SIMD_FLAGS_AVX2})
      target_include_directories(vector_math_bench SYSTEM PRIVATE ${XSIMD_INCLUDE_DIR}
                                 ${HWY_INCLUDE_DIR})
      target_link_libraries(vector_math_bench PRIVATE ${SLEEF_LIBRARY} ${HWY_LIBRARY}
                            benchmark::benchmark)
    endif()
  else()
    message(STATUS "Google Benchmark not found: quadmc_bench is not built")
  endif()
endif()

# The Python module's tests (pytest from Debian's python3-pytest), one ctest test per file.
if(QUADMC_HAVE_PYTHON)
  file(GLOB QUADMC_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(t ${QUADMC_PY_TESTS})
    get_filename_component(n ${t} NAME_WE)
    add_test(NAME python_${n}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python_${n} PROPERTIES LABELS python TIMEOUT 600
      ENVIRONMENT "PYTHONPATH=${QUADMC_PYTHON_DIR};QUADMC_EXE=$<TARGET_FILE:quadmc>;QUADMC_SOURCE_DIR=${CMAKE_SOURCE_DIR};QUADMC_BUILD_DIR=${CMAKE_BINARY_DIR};CMAKE_COMMAND=${CMAKE_COMMAND};PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()

# Claims as code (experiments/claims.py, scripts/claims.py): every README number about
# results equals results/claims.json, and the single-simulation claims re-measure to it
# (within each claim's tolerance). The Release tree only: the sanitizer build runs the
# same simulations in the C++ tests.
add_test(NAME claims_readme
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/claims.py --check-readme)
set_tests_properties(claims_readme PROPERTIES LABELS scripts TIMEOUT 60)
if(NOT QUADMC_SANITIZE AND NOT QUADMC_FUZZ)
  add_test(NAME claims_fast
           COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/claims.py --fast
                   --quadmc $<TARGET_FILE:quadmc> --work ${CMAKE_CURRENT_BINARY_DIR}/claims_fast
                   --compare ${CMAKE_SOURCE_DIR}/results/claims.json --jobs 2)
  set_tests_properties(claims_fast PROPERTIES LABELS scripts TIMEOUT 600)
endif()

# Controller plug-ins for tests/cli/plugin_cli_test.cpp (build/plugins/*.so): the C
# example examples/plugins/pd and the test plug-in tests/plugins/test_plugin.c, fine
# (qp_ok, qp_nan: non-finite commands from fail_at) or broken in one way each.
set(QUADMC_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/plugins)
function(quadmc_test_plugin target source)
  add_library(${target} MODULE ${source})
  target_include_directories(${target} PRIVATE ${CMAKE_SOURCE_DIR}/include)
  target_link_libraries(${target} PRIVATE m)
  target_compile_definitions(${target} PRIVATE ${ARGN})
  set_target_properties(${target} PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden
                        LIBRARY_OUTPUT_DIRECTORY ${QUADMC_TEST_PLUGIN_DIR})
  add_dependencies(cli_tests ${target})
endfunction()
quadmc_test_plugin(pd ${CMAKE_SOURCE_DIR}/examples/plugins/pd/pd.c)
# The C++ example: the built-in lee's header behind the ABI (EIGEN_DONT_VECTORIZE, as
# quadmc_core: the same arithmetic).
quadmc_test_plugin(lee_abi ${CMAKE_SOURCE_DIR}/examples/plugins/lee/lee.cpp
                   EIGEN_DONT_VECTORIZE)
target_link_libraries(lee_abi PRIVATE Eigen3::Eigen)
set(qp_src ${CMAKE_CURRENT_SOURCE_DIR}/plugins/test_plugin.c)
quadmc_test_plugin(qp_ok ${qp_src})
quadmc_test_plugin(qp_nan ${qp_src} QP_NAN QP_NAME="qp_nan")
quadmc_test_plugin(qp_abi ${qp_src} QP_ABI=99u)
quadmc_test_plugin(qp_noentry ${qp_src} QP_NO_ENTRY)
quadmc_test_plugin(qp_taken ${qp_src} QP_NAME="lee")
quadmc_test_plugin(qp_default ${qp_src} QP_DEFAULT=11.0)
# The out-of-tree path a user takes: cmake --install, then examples/plugins/pd built in
# its own directory against the installed package and run by the installed quadmc.
add_test(NAME plugin_out_of_tree
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plugins/out_of_tree.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(plugin_out_of_tree PROPERTIES LABELS cli TIMEOUT 300)
