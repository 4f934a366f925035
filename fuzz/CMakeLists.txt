# libFuzzer targets (configured only with -DROTBEAM_FUZZ=ON and clang; see fuzz/README.md).
# The library is compiled a second time, with the same sanitizers as the fuzzers, into
# rotbeam_fuzz; the normal `rotbeam` library of this build tree is left as it is.
set(ROTBEAM_FUZZ_SAN -fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer -g -UNDEBUG)

add_library(rotbeam_fuzz STATIC ${ROTBEAM_LIB_SOURCES})
target_include_directories(rotbeam_fuzz
  PUBLIC ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(rotbeam_fuzz PRIVATE _DEFAULT_SOURCE)
target_compile_options(rotbeam_fuzz PRIVATE ${ROTBEAM_WARN} ${ROTBEAM_FUZZ_SAN}
                       -fsanitize=fuzzer-no-link)
target_link_libraries(rotbeam_fuzz PUBLIC SUNDIALS::ida SUNDIALS::nvecserial
                      PkgConfig::LAPACKE PkgConfig::OPENBLAS PkgConfig::INIH PkgConfig::NLOPT m)

# fuzz_model: model files (rb_model_read_ini); fuzz_set: --set lines (rb_model_set) and the
# CLI's number and speed-list parsers (cli/args.c compiled in).
add_executable(fuzz_model fuzz_model.c fuzz_common.c)
add_executable(fuzz_set fuzz_set.c fuzz_common.c ${PROJECT_SOURCE_DIR}/cli/args.c)
foreach(t fuzz_model fuzz_set)
  target_compile_definitions(${t} PRIVATE _DEFAULT_SOURCE)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/cli)
  target_compile_options(${t} PRIVATE ${ROTBEAM_WARN} ${ROTBEAM_FUZZ_SAN} -fsanitize=fuzzer)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${t} PRIVATE rotbeam_fuzz)
endforeach()
