# Tests mirror the source tree; labels: unit, verification, pipeline.
# dynstab_add_test(<name> LABELS <label> SOURCES <files...> LIBS <targets...>)
# One label per test executable: gtest_discover_tests passes PROPERTIES through a generated
# script where a list value would split into separate arguments.
function(dynstab_add_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "LABELS;SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main dynstab_options)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_compile_definitions(${name} PRIVATE
    DYNSTAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}" DYNSTAB_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT}
                       DISCOVERY_TIMEOUT 60)
endfunction()

foreach(dir architecture common kinematics geometry mesh_io io mesher solver motion implicit distributed postproc app install)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
