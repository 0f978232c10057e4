# Header-only: the field tables of the libraries' settings structs (usv/settings/field_table.hpp).
add_library(usv_settings INTERFACE)
add_library(usv::settings ALIAS usv_settings)
target_include_directories(usv_settings INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
