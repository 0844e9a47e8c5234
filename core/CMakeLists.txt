add_library(cdem_core
  boundary.cpp
  bonding.cpp
  lattice.cpp
  mesoscale.cpp
  geometry.cpp
  packing.cpp
  specimen.cpp
  stress.cpp
  step.cpp
  uniaxial_tension.cpp
  verification.cpp
  voronoi.cpp)
target_include_directories(cdem_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cdem_core PUBLIC cdem_flags Boost::headers)
