# The Google Benchmark suite of the core (bench/README.md): the time step (core_bench.cpp) and the
# packing generator (packing_bench.cpp). Run it through scripts/bench.sh, which configures the
# `bench` preset (release flags) and writes bench/results/<machine>.csv and
# bench/results/<machine>-packing.csv.
add_executable(cdem_bench core_bench.cpp packing_bench.cpp)
target_link_libraries(cdem_bench PRIVATE cdem_config Boost::headers benchmark::benchmark)
