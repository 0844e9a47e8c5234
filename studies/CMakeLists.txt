# The study runner (studies/README.md): study files, seeds, the folder and its records, threads
# and MPI ranks.
find_package(Threads REQUIRED)
add_library(cdem_study study.cpp precision.cpp runner.cpp mpi_runner.cpp specimen_cache.cpp
  analysis.cpp cross_check.cpp stats_output.cpp quantities.cpp)
target_include_directories(cdem_study PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cdem_study PUBLIC cdem_config cdem_io cdem_stats Threads::Threads
  PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)

# Provenance written into study.h5: the commit at configure time and the flags of this build.
execute_process(COMMAND git rev-parse HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  OUTPUT_VARIABLE CDEM_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT CDEM_GIT_COMMIT)
  set(CDEM_GIT_COMMIT "unknown")
endif()
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type)
set(build_flags "${CMAKE_BUILD_TYPE}: ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type}} -ffp-contract=off")
if(CDEM_SANITIZE)
  string(APPEND build_flags " -fsanitize=address,undefined")
endif()
target_compile_definitions(cdem_study PRIVATE CDEM_VERSION="${PROJECT_VERSION}"
  CDEM_GIT_COMMIT="${CDEM_GIT_COMMIT}" CDEM_BUILD_FLAGS="${build_flags}")
if(CDEM_WITH_MPI)
  target_link_libraries(cdem_study PRIVATE MPI::MPI_CXX)
  target_compile_definitions(cdem_study PRIVATE CDEM_WITH_MPI=1)
endif()
