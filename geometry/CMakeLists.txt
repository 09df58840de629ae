add_library(dynstab_geometry src/geometry_stub.cpp)
add_library(dynstab::geometry ALIAS dynstab_geometry)
target_include_directories(dynstab_geometry PUBLIC include)
target_link_libraries(dynstab_geometry PUBLIC dynstab::common)
