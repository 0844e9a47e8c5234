# The statistics library (stats/README.md): estimators across realisations. Pure C++ on
# Boost.Math and Boost.Random (and xtensor for the damage maps), no dependence on core/, config/
# or io/.
add_library(cdem_stats descriptive.cpp bootstrap.cpp fits.cpp goodness.cpp kolmogorov.cpp
                       compare.cpp proportions.cpp circular.cpp convergence.cpp variance.cpp
                       damage_map.cpp envelope.cpp)
target_include_directories(cdem_stats PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cdem_stats PUBLIC Boost::headers xtensor PRIVATE cdem_flags)
