add_library(cdem_io h5.cpp particles_h5.cpp packing_file.cpp run_file.cpp calibration_file.cpp fracture_file.cpp
  png.cpp picture.cpp study_file.cpp study_reader.cpp)
target_link_libraries(cdem_io PUBLIC cdem_core HDF5::HDF5)
target_compile_definitions(cdem_io PRIVATE CDEM_VERSION="${PROJECT_VERSION}")
# PNG pictures (png.cpp): deflate and CRC-32 from zlib.
find_package(ZLIB REQUIRED)
target_link_libraries(cdem_io PRIVATE ZLIB::ZLIB)
