# The Google Benchmark suite of the core (bench/README.md). Run it through scripts/bench.sh, which
# configures the `bench` preset (release flags) and writes bench/results/<machine>.csv.
add_executable(cdem_bench core_bench.cpp)
target_link_libraries(cdem_bench PRIVATE cdem_core Boost::headers benchmark::benchmark)
