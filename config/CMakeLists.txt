add_library(cdem_config keys.cpp load.cpp material_file.cpp)
target_link_libraries(cdem_config PUBLIC cdem_core PRIVATE tomlplusplus::tomlplusplus)
