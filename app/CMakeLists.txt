add_executable(cdem main.cpp)
target_link_libraries(cdem PRIVATE cdem_config cdem_io cdem_study CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(cdem PRIVATE CDEM_VERSION="${PROJECT_VERSION}"
  CDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
