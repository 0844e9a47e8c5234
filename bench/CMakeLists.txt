# The Google Benchmark suite of the core (bench/README.md): the time step (core_bench.cpp) and the
# packing generator (packing_bench.cpp). Run it through scripts/bench.sh, which configures the
# `bench` preset (release flags) and writes bench/results/<machine>.csv and
# bench/results/<machine>-packing.csv.
add_executable(cdem_bench core_bench.cpp packing_bench.cpp)
target_link_libraries(cdem_bench PRIVATE cdem_config Boost::headers benchmark::benchmark)
# The contact family (contact_bench.cpp): its own executable, because its counters differ from
# cdem_bench's and the CSV reporter of scripts/bench.sh aborts on unseen counters.
add_executable(cdem_contact_bench contact_bench.cpp)
target_link_libraries(cdem_contact_bench PRIVATE cdem_core Boost::headers benchmark::benchmark)
# A failure run's step and its stages on the single-fibre case (failure_bench.cpp): its own
# executable, for the same reason, and because its fixture reads configs/cases/single_fibre.toml.
add_executable(cdem_failure_bench failure_bench.cpp)
target_link_libraries(cdem_failure_bench PRIVATE cdem_config benchmark::benchmark)
target_compile_definitions(cdem_failure_bench PRIVATE CDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The machine's streaming bound for the roofline of the step (stream_bench.cpp: a triad at
# cache-resident and memory-sized working sets); its own executable, its counters being its own.
add_executable(cdem_stream_bench stream_bench.cpp)
target_link_libraries(cdem_stream_bench PRIVATE cdem_flags benchmark::benchmark)
# Whole quasi-static failure runs against the explicit ones (quasi_static_speed.cpp, a plain
# driver: a run is seconds, not a kernel); bench/quasi_static_speed.sh writes its CSV.
add_executable(cdem_quasi_static_speed quasi_static_speed.cpp)
target_link_libraries(cdem_quasi_static_speed PRIVATE cdem_config)
target_compile_definitions(cdem_quasi_static_speed PRIVATE CDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The step's stages one by one at one and two threads (step_stages.cpp, a plain driver).
add_executable(cdem_step_stages step_stages.cpp)
target_link_libraries(cdem_step_stages PRIVATE cdem_core)
