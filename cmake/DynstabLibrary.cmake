# dynstab_library(<name> SOURCES <files...> [PUBLIC <targets...>] [PRIVATE <targets...>])
# One stage or floor library: the static library dynstab_<name>, its alias dynstab::<name>,
# its include/ folder public, linked to the PUBLIC and PRIVATE targets and, privately, to the
# project's warning and sanitizer options (dynstab_options).
function(dynstab_library name)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(dynstab_${name} ${L_SOURCES})
  add_library(dynstab::${name} ALIAS dynstab_${name})
  target_include_directories(dynstab_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(dynstab_${name} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE} dynstab_options)
endfunction()
