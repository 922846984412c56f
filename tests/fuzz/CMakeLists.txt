# libFuzzer harnesses (built with clang and -DQUADMC_FUZZ=ON by scripts/fuzz.sh; not part
# of the normal build): the INI/config reader, the distribution parser and the study-file
# reader (its attributes and datasets, and its bytes). Each has a seed corpus in corpus/<name>.
foreach(name config distribution study_reader h5_bytes)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE quadmc_core)
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_SOURCE_DIR}/src)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
