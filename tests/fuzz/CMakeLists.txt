# libFuzzer targets on the config parser and validator (scripts/fuzz.sh runs them; the `fuzz`
# configure preset sets clang and the sanitizer flags for every target).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "CDEM_FUZZ=ON needs clang (libFuzzer): cmake --preset fuzz, or "
                      "-DCMAKE_CXX_COMPILER=clang++")
endif()

# _GLIBCXX_ASSERTIONS: libstdc++ checks what the sanitizers do not see, e.g. dereferencing an
# empty std::optional (what toml++'s value<T>() returns when a conversion is not exact).
set(fuzz_compile -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                 -fno-omit-frame-pointer -D_GLIBCXX_ASSERTIONS)
set(fuzz_link -fsanitize=fuzzer,address,undefined)

# The parser's own sources, instrumented even when CMAKE_CXX_FLAGS is not the preset's. They are
# compiled here rather than linked from cdem_config and cdem_study so that a fuzz build does not
# compile the simulation core, HDF5 output and the study runners, which the parser does not call
# (material_file.cpp is the one config source that needs the core; nothing here uses it). The
# feasibility checks every loaded config passes through (core/feasibility.hpp) need the fibre
# layout's checks (geometry.cpp) and the radius distribution (packing.cpp): fuzzed with it.
add_library(cdem_fuzz_parser OBJECT
  ${PROJECT_SOURCE_DIR}/config/keys.cpp
  ${PROJECT_SOURCE_DIR}/config/load.cpp
  ${PROJECT_SOURCE_DIR}/core/feasibility.cpp
  ${PROJECT_SOURCE_DIR}/core/geometry.cpp
  ${PROJECT_SOURCE_DIR}/core/packing.cpp
  ${PROJECT_SOURCE_DIR}/studies/study.cpp)
target_include_directories(cdem_fuzz_parser PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cdem_fuzz_parser PUBLIC cdem_flags Boost::headers tomlplusplus::tomlplusplus)
target_compile_options(cdem_fuzz_parser PUBLIC ${fuzz_compile})

foreach(target fuzz_config fuzz_config_overrides)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE cdem_fuzz_parser)
  target_compile_definitions(${target} PRIVATE CDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${target} PRIVATE ${fuzz_link})
endforeach()
