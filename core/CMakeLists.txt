add_library(cdem_core
  boundary.cpp
  calibration.cpp
  bonding.cpp
  lattice.cpp
  mesoscale.cpp
  fracture.cpp
  quasi_static.cpp
  geometry.cpp
  hole_concentration.cpp
  interface.cpp
  packing.cpp
  rdef.cpp
  specimen.cpp
  static_solve.cpp
  stress.cpp
  step.cpp
  uniaxial_tension.cpp
  verification.cpp
  voronoi.cpp
  contact.cpp
  crack.cpp
  debonding.cpp
  tools.cpp
  state_check.cpp
  feasibility.cpp
  lanes.cpp
  parallel.cpp)
target_include_directories(cdem_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cdem_core PUBLIC cdem_flags Boost::headers Eigen3::Eigen OpenMP::OpenMP_CXX)
# The state-checking mode on by default (core/state_check.hpp; the sanitizer preset's tests).
target_compile_definitions(cdem_core PUBLIC CDEM_CHECK_STATE_DEFAULT=$<BOOL:${CDEM_CHECK_STATE}>)
